#pragma once
// One line from an exception and everything nested in it: "outer: inner: innermost".

#include <exception>
#include <string>

namespace dvm::pipeline {

std::string ErrorText(const std::exception& error);
std::string ErrorText(const std::exception_ptr& error);

}  // namespace dvm::pipeline
