#include "render_options.h"

#include <cstdio>
#include <iostream>
#include <sstream>

#include "command_main.h"

extern "C" {
#include <libavutil/log.h>
}

namespace dvm::app {

void AddRenderOptions(CLI::App& app, RenderCliOptions& o) {
  render::SceneOptions& scene = o.render.scene;
  app.add_option("--size", o.size, "frame size WIDTHxHEIGHT (even numbers)")->capture_default_str();
  app.add_option("--mouth-width-px", scene.mouth_width_px,
                 "neutral mouth width MW0 in px (40 is GRID-like, 200 a close-up)")
      ->capture_default_str();
  app.add_option("--face", scene.face_path, "composite onto this face photo (JPEG, PNG …)");
  app.add_option("--face-mouth", o.face_mouth,
                 "X,Y,W: the photo's mouth centre and width in its px (default: measured on "
                 "facedetect's grace_hopper_512x512.jpg)");
  app.add_option("--fps", o.render.fps, "frame rate")->capture_default_str();
  app.add_option("--crf", o.render.crf, "H.264 quality, 0 (lossless) .. 51")->capture_default_str();
  app.add_option("--preset", o.render.preset, "x264 preset (ultrafast … veryslow)")->capture_default_str();
  app.add_option("--noise", scene.noise_sigma, "sensor noise sigma, grey levels")->capture_default_str();
  app.add_option("--blur", scene.blur_sigma_px, "camera blur sigma, px")->capture_default_str();
  app.add_option("--light-drift", scene.light_drift, "illumination drift, fraction (e.g. 0.1)")
      ->capture_default_str();
  app.add_flag("--motion", scene.motion, "small head translation, rotation and scale over time");
  app.add_option("--seed", o.seed, "seed of every perturbation")->capture_default_str();
  app.add_option("--speaker-seed", o.speaker_seed, "seed of the speaker's look (default: --seed)");
}

render::RenderOptions ToRenderOptions(const RenderCliOptions& o) {
  render::RenderOptions options = o.render;
  char x = 0;
  std::istringstream size(o.size);
  if (!(size >> options.scene.width_px >> x >> options.scene.height_px) || x != 'x' || !size.eof()) {
    throw UsageError("--size must look like 640x480, not '" + o.size + "'");
  }
  if (!o.face_mouth.empty()) {
    if (options.scene.face_path.empty()) throw UsageError("--face-mouth needs --face");
    char c1 = 0, c2 = 0;
    std::istringstream mouth(o.face_mouth);
    if (!(mouth >> options.scene.face_mouth_x_px >> c1 >> options.scene.face_mouth_y_px >> c2 >>
          options.scene.face_mouth_width_px) || c1 != ',' || c2 != ',' || !mouth.eof()) {
      throw UsageError("--face-mouth must look like 268,262,77, not '" + o.face_mouth + "'");
    }
  }
  options.scene.seed = o.seed;
  options.scene.speaker_seed = o.speaker_seed != 0 ? o.speaker_seed : o.seed;
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  return options;
}

void QuietFfmpegLog() { av_log_set_level(AV_LOG_ERROR); }

void ShowProgress(const std::string& label, long done, long total) {
  if (!StderrIsTerminal() || (done % 10 != 0 && done != total)) return;
  std::cerr << "\r" << label << ": frame " << done << "/" << total << std::flush;
  if (done == total) std::cerr << "\r\033[K" << std::flush;
}

}  // namespace dvm::app
