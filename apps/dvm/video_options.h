#pragma once
// What the commands that read video share on the command line (`dvm track`, `train`,
// `batch`, `eval`): --deinterlace, what the reader does with interlaced frames, and
// --starts, how many tracks the tracker runs side by side.

#include <CLI/CLI.hpp>
#include <string>

#include "media/video_reader.h"

namespace dvm::app {

// --deinterlace frames|fields|off into `mode` (CLI11 checks the value).
void AddDeinterlaceOption(CLI::App& app, std::string& mode);
// The reader's setting for a --deinterlace value.
media::Deinterlace DeinterlaceMode(const std::string& mode);
// --starts N into `starts` (1..tracking::kMaxStarts, CLI11 checks the range).
void AddStartsOption(CLI::App& app, int& starts);

}  // namespace dvm::app
