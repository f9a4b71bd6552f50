#include "render/video_renderer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.h"

namespace dvm::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Where each SPEC parameter sits in `curves`; throws naming a missing one.
std::vector<size_t> MouthColumns(const model::Curves& curves) {
  std::vector<size_t> columns;
  for (const std::string& name : model::DefaultParameters()) {
    auto it = std::find(curves.parameters.begin(), curves.parameters.end(), name);
    if (it == curves.parameters.end()) {
      throw std::invalid_argument("curves lack the mouth parameter '" + name + "'");
    }
    columns.push_back(static_cast<size_t>(it - curves.parameters.begin()));
  }
  return columns;
}

double Interpolate(const std::vector<double>& times, const std::vector<double>& values, double t) {
  if (t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  const size_t k = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
  const double w = (t - times[k - 1]) / (times[k] - times[k - 1]);
  return values[k - 1] + w * (values[k] - values[k - 1]);
}

io::Track EmptyTruth() {
  io::Track truth;
  truth.parameters = model::DefaultParameters();
  truth.extra_columns = {"width_mw", "opening_mw", "upper_mw", "lower_mw",
                         "centre_x_px", "centre_y_px", "angle_deg", "mw0_px"};
  return truth;
}

}  // namespace

bool RenderOptions::IsValid(std::string* why) const {
  if (!scene.IsValid(why)) return false;
  if (!(fps > 0.0 && fps <= 1000.0)) {
    if (why) *why = "fps must lie in (0, 1000]";
    return false;
  }
  media::VideoWriterOptions writer = WriterOptions();
  writer.frame_rate = media::FrameRateFromFps(fps);
  return writer.IsValid(why);
}

media::VideoWriterOptions RenderOptions::WriterOptions() const {
  media::VideoWriterOptions writer;
  writer.width = scene.width_px;
  writer.height = scene.height_px;
  if (fps > 0.0 && fps <= 1000.0) writer.frame_rate = media::FrameRateFromFps(fps);
  writer.crf = crf;
  writer.preset = preset;
  writer.threads = encoder_threads;
  return writer;
}

std::vector<double> FrameTimesMs(double duration_ms, media::FrameRate rate) {
  if (!(duration_ms >= 0.0 && std::isfinite(duration_ms))) {
    throw std::invalid_argument("render duration must be zero or positive ms");
  }
  std::vector<double> times;
  for (long i = 0;; ++i) {
    const double t = rate.FrameTimeMs(i);
    if (t > duration_ms + 1e-3) break;
    times.push_back(t);
  }
  return times;
}

model::Curves FrameCurvesFromModel(const model::VisemeModel& model, const model::Timeline& timeline,
                                   const std::vector<double>& frame_times_ms) {
  return model::Synthesize(model, timeline, frame_times_ms);
}

model::Curves FrameCurvesFromCurves(const model::Curves& curves,
                                    const std::vector<double>& frame_times_ms) {
  const std::vector<size_t> columns = MouthColumns(curves);
  if (curves.times_ms.empty()) throw std::invalid_argument("curves have no samples");
  model::Curves out;
  out.times_ms = frame_times_ms;
  out.parameters = model::DefaultParameters();
  for (size_t column : columns) {
    std::vector<double> values;
    values.reserve(frame_times_ms.size());
    for (double t : frame_times_ms) values.push_back(Interpolate(curves.times_ms, curves.values[column], t));
    out.values.push_back(std::move(values));
  }
  return out;
}

RenderReport RenderVideo(const model::Curves& frame_curves, const media::AudioTrack* audio,
                         const RenderOptions& options, const std::string& video_path,
                         const std::string& truth_path, const RenderProgress& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("render options: " + why);
  const std::vector<size_t> columns = MouthColumns(frame_curves);
  const media::FrameRate rate = media::FrameRateFromFps(options.fps);
  const long total = static_cast<long>(frame_curves.times_ms.size());
  if (total == 0) throw std::invalid_argument("nothing to render: the curves have no frames");
  for (long i = 0; i < total; ++i) {
    if (std::abs(frame_curves.times_ms[i] - rate.FrameTimeMs(i)) > 1e-3) {
      throw std::invalid_argument("curve sample " + std::to_string(i) + " at " +
                                  std::to_string(frame_curves.times_ms[i]) +
                                  " ms is not at frame time " + std::to_string(rate.FrameTimeMs(i)) +
                                  " ms: sample the curves with FrameTimesMs");
    }
  }

  FaceScene scene(options.scene);
  io::AtomicFile video(video_path);
  media::VideoWriter writer(video.stream(), options.WriterOptions(), audio, video_path);
  RenderReport report;
  report.truth = EmptyTruth();
  media::VideoFrame frame;
  for (long i = 0; i < total; ++i) {
    const MouthParametersMw mouth{frame_curves.values[columns[0]][i], frame_curves.values[columns[1]][i],
                                  frame_curves.values[columns[2]][i], frame_curves.values[columns[3]][i]};
    const double time_ms = rate.FrameTimeMs(i);
    const FrameTruth truth = scene.Render(time_ms, mouth, &frame);
    writer.Write(frame);
    io::TrackFrame row;
    row.frame = i;
    row.time_ms = time_ms;
    row.values = {truth.shape_px.width_px, truth.shape_px.opening_px, truth.shape_px.upper_px,
                  truth.shape_px.lower_px};
    row.extra = {truth.shape_mw.width, truth.shape_mw.opening, truth.shape_mw.upper,
                 truth.shape_mw.lower, truth.pose.centre_x_px, truth.pose.centre_y_px,
                 truth.pose.angle_rad * 180.0 / kPi, truth.mw0_px};
    report.truth.frames.push_back(std::move(row));
    if (truth.clamped) ++report.clamped_frames;
    if (progress) progress(i + 1, total);
  }
  writer.Finish();
  video.Commit();
  io::WriteTrack(truth_path, report.truth);
  report.frames = total;
  report.duration_ms = rate.FrameTimeMs(total);
  return report;
}

}  // namespace dvm::render
