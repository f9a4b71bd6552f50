#pragma once
// Command-line options shared by `dvm render` and `dvm render-corpus`: the scene, its
// perturbations and the encoder; and the progress line both draw on a terminal.

#include <CLI/CLI.hpp>
#include <string>

#include "render/video_renderer.h"

namespace dvm::app {

struct RenderCliOptions {
  render::RenderOptions render;
  std::string size = "640x480";
  std::string face_mouth;  // "X,Y,W" in the photo's px
  std::uint64_t seed = 1;
  std::uint64_t speaker_seed = 0;  // 0: the same as seed
};

void AddRenderOptions(CLI::App& app, RenderCliOptions& options);

// The library options; throws UsageError for a malformed --size or --face-mouth or
// options the renderer rejects.
render::RenderOptions ToRenderOptions(const RenderCliOptions& options);

// Keeps FFmpeg's informational lines (x264's settings banner) off stderr: only its
// errors show. Process-wide, so the command decides, not the library.
void QuietFfmpegLog();

// "label: done/total" redrawn in place on stderr when it is a terminal; nothing otherwise.
void ShowProgress(const std::string& label, long done, long total);

}  // namespace dvm::app
