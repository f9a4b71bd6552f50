#include "media/av_error.h"

#include <stdexcept>

extern "C" {
#include <libavutil/error.h>
}

namespace dvm::media {

std::string AvErrorText(int status) {
  char buffer[AV_ERROR_MAX_STRING_SIZE] = {0};
  if (av_strerror(status, buffer, sizeof(buffer)) < 0) return "error " + std::to_string(status);
  return buffer;
}

int ThrowIfAvError(int status, const std::string& context) {
  if (status < 0) throw std::runtime_error(context + ": " + AvErrorText(status));
  return status;
}

}  // namespace dvm::media
