#pragma once
// What the commands that read video share on the command line (`dvm track`, `train`,
// `batch`, `eval`): --deinterlace, what the reader does with interlaced frames.

#include <CLI/CLI.hpp>
#include <string>

#include "media/video_reader.h"

namespace dvm::app {

// --deinterlace frames|fields|off into `mode` (CLI11 checks the value).
void AddDeinterlaceOption(CLI::App& app, std::string& mode);
// The reader's setting for a --deinterlace value.
media::Deinterlace DeinterlaceMode(const std::string& mode);

}  // namespace dvm::app
