#pragma once
// The one wrapper of FFmpeg status codes: throws std::runtime_error with av_strerror's
// text, prefixed by what was being done (name the file there).
//
//   dvm::media::ThrowIfAvError(avformat_open_input(&ctx, path.c_str(), nullptr, nullptr),
//                              "cannot open '" + path + "'");

#include <string>

namespace dvm::media {

// Returns status when it is >= 0; throws otherwise.
int ThrowIfAvError(int status, const std::string& context);
std::string AvErrorText(int status);

}  // namespace dvm::media
