#pragma once
// Small helpers for writing JSON by hand: a quoted, escaped string; a number (null for
// NaN and infinities, 9+ significant digits otherwise).

#include <string>

namespace dvm::io {

std::string JsonString(const std::string& text);
std::string JsonNumber(double value);

}  // namespace dvm::io
