#include "pipeline/error_text.h"

namespace dvm::pipeline {

std::string ErrorText(const std::exception& error) {
  std::string text = error.what();
  try {
    std::rethrow_if_nested(error);
  } catch (const std::exception& inner) {
    const std::string rest = ErrorText(inner);
    if (!rest.empty() && text.find(rest) == std::string::npos) text += ": " + rest;
  } catch (...) {
    text += ": unknown error";
  }
  return text;
}

std::string ErrorText(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return ErrorText(e);
  } catch (...) {
    return "unknown error";
  }
}

}  // namespace dvm::pipeline
