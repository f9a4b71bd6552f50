#pragma once
// `dvm render` as a library call: mouth-parameter curves (MW0) → an H.264 MP4 of a
// synthetic face speaking them, with an optional soundtrack, and the truth track.
//
// Frame i is drawn at t_i = i / fps (FrameTimesMs) and shows at exactly that time in the
// video. The truth CSV is a track (io::WriteTrack, readable by io::ReadTrack):
//   frame, time_ms, width, opening, upper, lower        (px, measured on the contour)
//   width_mw, opening_mw, upper_mw, lower_mw            (MW0 units: px / mw0_px)
//   centre_x_px, centre_y_px, angle_deg, mw0_px         (corner midpoint, corner line)
//   confidence (1), status (ok)
// so a tracker's output and the truth compare column by column.
//
//   auto times = dvm::render::FrameTimesMs(2000.0, dvm::media::FrameRateFromFps(25));
//   auto curves = dvm::render::FrameCurvesFromModel(model, timeline, times);
//   dvm::render::RenderReport r =
//       dvm::render::RenderVideo(curves, nullptr, {}, "out.mp4", "truth.csv");

#include <functional>
#include <string>
#include <vector>

#include "io/curve_csv.h"
#include "media/video_writer.h"
#include "model/synthesis.h"
#include "render/face_scene.h"

namespace dvm::render {

struct RenderOptions {
  SceneOptions scene;
  double fps = 25.0;
  int crf = 23;
  std::string preset = "veryfast";
  int encoder_threads = 1;  // 1: the same seed gives the same bytes on any machine

  bool IsValid(std::string* why) const;
  media::VideoWriterOptions WriterOptions() const;
};

// The times of the frames from 0 up to and including duration_ms (to within 1 µs).
std::vector<double> FrameTimesMs(double duration_ms, media::FrameRate rate);

// The mouth curves at the frame times, from a model and a phone timeline (exactly
// model::Synthesize) …
model::Curves FrameCurvesFromModel(const model::VisemeModel& model, const model::Timeline& timeline,
                                   const std::vector<double>& frame_times_ms);
// … or from curve samples (a curve CSV), linearly interpolated and held at the first and
// last value outside them. Throws std::invalid_argument naming a missing parameter.
model::Curves FrameCurvesFromCurves(const model::Curves& curves,
                                    const std::vector<double>& frame_times_ms);

struct RenderReport {
  long frames = 0;
  double duration_ms = 0.0;  // of the video: frames / fps
  long clamped_frames = 0;   // frames whose requested shape could not be drawn as asked
  io::Track truth;
};

using RenderProgress = std::function<void(long frames_done, long frames_total)>;

// Renders one frame per sample of `frame_curves` (MW0 units; must hold width, opening,
// upper and lower; its times must be FrameTimesMs of options.fps), encodes them with
// `audio` (null: no audio track) into video_path and writes the truth to truth_path, each
// atomically. Throws std::invalid_argument for bad options or curves, std::runtime_error
// for I/O.
RenderReport RenderVideo(const model::Curves& frame_curves, const media::AudioTrack* audio,
                         const RenderOptions& options, const std::string& video_path,
                         const std::string& truth_path, const RenderProgress& progress = {});

}  // namespace dvm::render
