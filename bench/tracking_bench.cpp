// bench_tracking [--accuracy] [--interlaced] [--speed] [--live] [--frames N] [--seeds N] [--starts N]
//                [--threads N]
// bench_tracking --dump WIDTH splines|ellipses NOISE BLUR DIR   (one case, frame by frame;
//                seed 11, or DVM_BENCH_SEED)
//
// Accuracy: drawn mouths (tests/tracking/drawn_mouth.h: ellipses and splines, two noise
// levels, mouths 40 to 240 px, several seeds), then `dvm render`'s own mouths (plain face
// and photograph, motion, noise), encoded as H.264 (CRF 23), tracked from the file,
// compared with the drawn truth; each table ends with the targets. Interlaced:
// drawn mouths at 50 frames/s woven by ffmpeg (tinterlace) into half as many interlaced
// frames, read as stored, deinterlaced one frame per frame and one per field.
// Speed: every GRID clip, `ffmpeg -threads 1 -i … -f null -` against `TrackVideo`
// (decode + track + CSV write, one decoding thread) in the same run, best of 2 each;
// --starts N tracks from N starts (TrackVideoOptions::starts, `dvm track --starts`), here
// and in the live stream, on --threads N threads (default 1).
// Live: a GRID clip fed into a FIFO by `ffmpeg -re` as y4m, tracked in live mode: work per
// frame and drops. Memory: peak RSS after a 3 s clip and after the same clip looped 40×.
// With no option all parts run. For looking closer at the renders table:
// DVM_BENCH_DUMP=1 prints every rendered frame's truth and track (DVM_BENCH_DUMP=DIR also
// keeps the last video and its overlay there), DVM_BENCH_RENDER_MW0=N keeps only the
// cases of that mouth size, DVM_BENCH_DRAWN_WIDTH=N only the drawn ones of that width.

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "render/face_scene.h"
#include "tracking/drawn_mouth.h"
#include "media/video_reader.h"
#include "tracking/track_video.h"

namespace fs = std::filesystem;
using dvm::testing::DrawOptions;
using dvm::testing::DrawStyle;
using dvm::testing::ErrorStats;

namespace {

struct Case {
  double width_px;
  DrawStyle style;
  double noise;
  double blur;
};

std::vector<dvm::testing::TrackedMouth> Tracked(const dvm::io::Track& track) {
  std::vector<dvm::testing::TrackedMouth> out;
  for (const auto& f : track.frames) out.push_back({f.ok, f.values[0], f.values[1], f.values[2], f.values[3]});
  return out;
}

// Several seeds of one case: mean errors (lost frames summed), worst p99 and closed share.
struct SeedSummary {
  ErrorStats mean;
  double worst_p99 = 0.0, worst_closed = 1.0;
  void Add(const ErrorStats& e, int seeds) {
    mean.mae_width += e.mae_width / seeds;
    mean.mean_signed_width += e.mean_signed_width / seeds;
    mean.mae_opening += e.mae_opening / seeds;
    mean.mean_signed_opening += e.mean_signed_opening / seeds;
    mean.mae_upper += e.mae_upper / seeds;
    mean.mae_lower += e.mae_lower / seeds;
    mean.lost += e.lost;
    worst_p99 = std::max(worst_p99, e.p99_opening);
    worst_closed = std::min(worst_closed, e.closed_ok_fraction);
  }
};

// One seeded run of a case drawn: its truth, its frames and the region to search.
struct Drawn {
  std::vector<dvm::testing::DrawnMouth> truth;
  std::vector<cv::Mat> images;
  dvm::tracking::MouthRegionPx roi;
};

Drawn Draw(const Case& c, unsigned seed, int frames) {
  const int width = std::max(160, static_cast<int>(2.4 * c.width_px) & ~1);
  const int height = std::max(120, static_cast<int>(1.8 * c.width_px) & ~1);
  const cv::Point2d centre(0.5 * width + 0.37, 0.5 * height - 0.21);
  Drawn d;
  d.truth = dvm::testing::MouthSequence(frames, c.width_px, centre, seed);
  DrawOptions draw;
  draw.style = c.style;
  draw.noise_sigma = c.noise;
  draw.blur_sigma_px = c.blur;
  cv::RNG rng(seed * 7919u + 1u);
  for (const auto& m : d.truth) d.images.push_back(dvm::testing::DrawMouthFrame(m, draw, cv::Size(width, height), &rng));
  const cv::Rect roi = dvm::testing::MouthRoi(centre, c.width_px);
  d.roi = {roi.x, roi.y, roi.width, roi.height};
  return d;
}

// With `dump`, prints every frame's truth and track and keeps the video and an overlay.
ErrorStats RunDrawn(const fs::path& dir, const Case& c, unsigned seed, int frames, bool dump = false) {
  const Drawn drawn = Draw(c, seed, frames);
  const auto& truth = drawn.truth;
  const std::string video = (dir / "drawn.mp4").string();
  dvm::testing::WriteVideo(video, drawn.images, 23);
  dvm::tracking::TrackVideoOptions options;
  options.input = video;
  options.use_roi = true;
  options.roi = drawn.roi;
  if (dump) options.overlay_path = (dir / "drawn_overlay.mp4").string();
  const auto result = dvm::tracking::TrackVideo(options);
  const auto tracked = Tracked(result.track);
  if (dump) {
    std::printf("frame  width(t/m)  opening(t/m)  upper(t/m)  lower(t/m)  ok  centre_x(t/m)  centre_y(t/m)  "
                "angle(t/m)\n");
    for (size_t k = 0; k < truth.size() && k < tracked.size(); ++k) {
      const std::vector<double>& where = result.track.frames[k].extra;  // centre x, centre y, angle
      auto at = [&where](size_t i) { return i < where.size() ? where[i] : std::nan(""); };
      std::printf("%4zu  %6.2f %6.2f  %6.2f %6.2f  %6.2f %6.2f  %6.2f %6.2f  %d  %7.2f %7.2f  %7.2f %7.2f  %+.4f %+.4f\n",
                  k, truth[k].width_px, tracked[k].width_px, truth[k].opening_px, tracked[k].opening_px,
                  truth[k].upper_px, tracked[k].upper_px, truth[k].lower_px, tracked[k].lower_px,
                  tracked[k].ok ? 1 : 0, truth[k].centre_x_px, at(0), truth[k].centre_y_px, at(1),
                  truth[k].angle_rad, at(2));
    }
  }
  return dvm::testing::CompareWithTruth(truth, tracked);
}

void Accuracy(const fs::path& dir, int frames, int seeds) {
  std::printf("accuracy on drawn mouths (H.264 CRF 23, %d frames a run, %d seeds)\n", frames, seeds);
  std::printf("%6s %-8s %5s %4s | %7s %7s %7s %7s %7s %7s | %6s %5s\n", "width", "style", "noise", "blur",
              "width", "wbias", "opening", "upper", "lower", "p99op", "closed", "lost");
  const std::vector<Case> cases = {
      {40, DrawStyle::kSplines, 2, 0.6},  {40, DrawStyle::kEllipses, 2, 0.6},
      {40, DrawStyle::kSplines, 5, 0.9},  {100, DrawStyle::kSplines, 2, 0.6},
      {100, DrawStyle::kEllipses, 2, 0.6}, {100, DrawStyle::kSplines, 6, 1.0},
      {100, DrawStyle::kEllipses, 6, 1.0}, {160, DrawStyle::kSplines, 6, 1.2},
      {240, DrawStyle::kSplines, 6, 1.5},  {240, DrawStyle::kEllipses, 6, 1.5},
  };
  for (const Case& c : cases) {
    if (const char* only = std::getenv("DVM_BENCH_DRAWN_WIDTH")) {
      if (c.width_px != std::atof(only)) continue;
    }
    SeedSummary sum;
    for (int s = 0; s < seeds; ++s) sum.Add(RunDrawn(dir, c, 11u + static_cast<unsigned>(s), frames), seeds);
    std::printf("%6.0f %-8s %5.1f %4.1f | %7.3f %+7.3f %7.3f %7.3f %7.3f %7.3f | %5.1f%% %5d\n", c.width_px,
                c.style == DrawStyle::kSplines ? "splines" : "ellipses", c.noise, c.blur, sum.mean.mae_width,
                sum.mean.mean_signed_width, sum.mean.mae_opening, sum.mean.mae_upper, sum.mean.mae_lower,
                sum.worst_p99, 100.0 * sum.worst_closed, sum.mean.lost);
    std::fflush(stdout);
  }
  std::printf("targets: >=100 px: width <= 1.0, opening <= 0.5, upper/lower <= 0.8, p99 opening <= 2, "
              "no lost; 40 px: width <= 1.0, opening <= 0.5; closed ok >= 95 %%\n\n");
}

// Drawn frames (2 × `frames` of them, "50 frames/s") woven into `frames` interlaced ones
// (the top field from the even frames), read as `mode` says, against the drawn moments
// they show: the top field's for one frame per frame, every one for one per field.
ErrorStats RunInterlaced(const fs::path& dir, const Case& c, dvm::media::Deinterlace mode, unsigned seed,
                         int frames) {
  const Drawn d = Draw(c, seed, 2 * frames);
  const auto& truth = d.truth;
  const fs::path drawn = dir / "drawn.mp4", woven = dir / "woven.mp4";
  dvm::testing::WriteVideo(drawn.string(), d.images, 12);
  const std::string weave = "ffmpeg -nostdin -v error -y -i '" + drawn.string() +
                            "' -vf tinterlace=mode=interleave_top -flags +ildct+ilme -c:v libx264 -crf 23 "
                            "-x264-params tff=1 '" + woven.string() + "'";
  if (std::system(weave.c_str()) != 0) {
    std::fprintf(stderr, "bench_tracking: failed: %s\n", weave.c_str());
    std::exit(1);
  }
  dvm::tracking::TrackVideoOptions options;
  options.input = woven.string();
  options.use_roi = true;
  options.roi = d.roi;
  options.source.deinterlace = mode;
  const auto result = dvm::tracking::TrackVideo(options);
  if (mode == dvm::media::Deinterlace::kFields) return dvm::testing::CompareWithTruth(truth, Tracked(result.track));
  std::vector<dvm::testing::DrawnMouth> top_fields;
  for (size_t k = 0; k < truth.size(); k += 2) top_fields.push_back(truth[k]);
  return dvm::testing::CompareWithTruth(top_fields, Tracked(result.track));
}

void InterlacedAccuracy(const fs::path& dir, int frames, int seeds) {
  std::printf("accuracy on interlaced video (drawn at 50 frames/s, woven by ffmpeg into %d interlaced "
              "frames, H.264 CRF 23, %d seeds)\n", frames / 2, seeds);
  std::printf("%6s %-8s %5s %4s %-7s | %7s %7s %7s %7s %7s %7s | %6s %5s\n", "width", "style", "noise", "blur",
              "read", "width", "wbias", "opening", "upper", "lower", "p99op", "closed", "lost");
  using dvm::media::Deinterlace;
  const std::vector<Case> cases = {{40, DrawStyle::kSplines, 2, 0.6}, {100, DrawStyle::kSplines, 6, 1.0}};
  for (const Case& c : cases) {
    for (const Deinterlace mode : {Deinterlace::kOff, Deinterlace::kFrames, Deinterlace::kFields}) {
      SeedSummary sum;
      for (int s = 0; s < seeds; ++s) {
        sum.Add(RunInterlaced(dir, c, mode, 11u + static_cast<unsigned>(s), frames / 2), seeds);
      }
      const char* read = mode == Deinterlace::kOff ? "stored" : mode == Deinterlace::kFrames ? "frames" : "fields";
      std::printf("%6.0f %-8s %5.1f %4.1f %-7s | %7.3f %+7.3f %7.3f %7.3f %7.3f %7.3f | %5.1f%% %5d\n", c.width_px,
                  "splines", c.noise, c.blur, read, sum.mean.mae_width, sum.mean.mean_signed_width,
                  sum.mean.mae_opening, sum.mean.mae_upper, sum.mean.mae_lower, sum.worst_p99,
                  100.0 * sum.worst_closed, sum.mean.lost);
      std::fflush(stdout);
    }
  }
  std::printf("read: stored = as the file stores them, frames = deinterlaced one frame per frame "
              "(the default), fields = one per field; targets as above\n\n");
}

// `dvm render`'s own mouths (render::FaceScene: lip shading, teeth, a tongue, the closed
// lips' seam, a speaker's look), on its plain face with an ROI or composited onto the
// facedetect photograph (found by the face detector), through H.264.
struct RenderCase {
  double mw0_px;
  bool photo;
  bool motion;
  double noise;
  double blur;
};

ErrorStats RunRendered(const fs::path& dir, const RenderCase& c, unsigned seed, int frames) {
  dvm::render::SceneOptions scene;
  scene.mouth_width_px = c.mw0_px;
  if (c.photo) {
    scene.face_path = dvm::render::kSampleFacePhoto;
    scene.width_px = std::max(320, static_cast<int>(5.4 * c.mw0_px) & ~1);
    scene.height_px = (scene.width_px * 3 / 4) & ~1;
  } else {
    scene.width_px = std::max(160, static_cast<int>(2.4 * c.mw0_px) & ~1);
    scene.height_px = std::max(120, static_cast<int>(1.8 * c.mw0_px) & ~1);
  }
  scene.motion = c.motion;
  scene.noise_sigma = c.noise;
  scene.blur_sigma_px = c.blur;
  scene.seed = seed;
  scene.speaker_seed = seed + 100;
  dvm::render::FaceScene face(scene);
  // The drawn-mouth sequence in MW0 units (its scale is 1 / 100 of the mean width).
  const auto sequence = dvm::testing::MouthSequence(frames, 1.0, cv::Point2d(0, 0), seed);
  std::vector<dvm::testing::DrawnMouth> truth;
  std::vector<cv::Mat> images;
  dvm::media::VideoFrame frame;
  for (int k = 0; k < frames; ++k) {
    const auto& m = sequence[static_cast<size_t>(k)];
    const dvm::render::FrameTruth t = face.Render(40.0 * k, {m.width_px, m.opening_px, m.upper_px, m.lower_px}, &frame);
    dvm::testing::DrawnMouth drawn;
    drawn.width_px = t.shape_px.width_px;
    drawn.opening_px = t.shape_px.opening_px;
    drawn.upper_px = t.shape_px.upper_px;
    drawn.lower_px = t.shape_px.lower_px;
    drawn.centre_x_px = t.pose.centre_x_px;
    drawn.centre_y_px = t.pose.centre_y_px;
    truth.push_back(drawn);
    images.push_back(cv::Mat(frame.height, frame.width, CV_8UC3, frame.pixels.data()).clone());
  }
  const char* dump = std::getenv("DVM_BENCH_DUMP");
  const fs::path keep = dump != nullptr && fs::is_directory(dump) ? fs::path(dump) : dir;
  const std::string video = (keep / "rendered.mp4").string();
  dvm::testing::WriteVideo(video, images, 23);
  dvm::tracking::TrackVideoOptions options;
  options.input = video;
  if (keep != dir) options.overlay_path = (keep / "rendered_overlay.mp4").string();
  if (!c.photo) {
    const cv::Rect roi = dvm::testing::MouthRoi({truth[0].centre_x_px, truth[0].centre_y_px}, c.mw0_px);
    options.use_roi = true;
    options.roi = {roi.x, roi.y, roi.width, roi.height};
  }
  const auto tracked = Tracked(dvm::tracking::TrackVideo(options).track);
  if (dump != nullptr) {
    for (size_t k = 0; k < truth.size() && k < tracked.size(); ++k) {
      std::printf("%4zu  %6.2f %6.2f  %6.2f %6.2f  %6.2f %6.2f  %6.2f %6.2f\n", k, truth[k].width_px,
                  tracked[k].width_px, truth[k].opening_px, tracked[k].opening_px, truth[k].upper_px,
                  tracked[k].upper_px, truth[k].lower_px, tracked[k].lower_px);
    }
  }
  return dvm::testing::CompareWithTruth(truth, tracked);
}

void RenderedAccuracy(const fs::path& dir, int frames, int seeds) {
  std::printf("accuracy on dvm render's mouths (H.264 CRF 23, %d frames a run, %d seeds)\n", frames, seeds);
  std::printf("%6s %-6s %-6s %5s %4s | %7s %7s %7s %7s %7s %7s %7s | %6s %5s\n", "MW0", "face", "motion",
              "noise", "blur", "width", "wbias", "opening", "obias", "upper", "lower", "p99op", "closed", "lost");
  const bool photo = fs::exists(dvm::render::kSampleFacePhoto);
  std::vector<RenderCase> cases = {
      {40, false, false, 2, 0.6}, {100, false, false, 2, 0.6}, {100, false, true, 6, 1.0}, {160, false, true, 6, 1.2},
      {240, false, true, 6, 1.5}, {320, false, true, 6, 1.8}, {400, false, true, 6, 2.0},
  };
  if (photo) {
    // GRID's size on the photo face, still and moving, then the sample corpus' framing.
    cases.push_back({40, true, false, 2, 0.6});
    cases.push_back({40, true, true, 2, 0.6});
    cases.push_back({60, true, true, 2, 0.6});
  }
  if (const char* only = std::getenv("DVM_BENCH_RENDER_MW0")) {
    std::vector<RenderCase> kept;
    for (const RenderCase& c : cases) if (c.mw0_px == std::atof(only)) kept.push_back(c);
    cases = kept;
  }
  for (const RenderCase& c : cases) {
    SeedSummary sum;
    for (int s = 0; s < seeds; ++s) sum.Add(RunRendered(dir, c, 21u + static_cast<unsigned>(s), frames), seeds);
    std::printf("%6.0f %-6s %-6s %5.1f %4.1f | %7.3f %+7.3f %7.3f %+7.3f %7.3f %7.3f %7.3f | %5.1f%% %5d\n",
                c.mw0_px, c.photo ? "photo" : "plain", c.motion ? "yes" : "no", c.noise, c.blur,
                sum.mean.mae_width, sum.mean.mean_signed_width, sum.mean.mae_opening, sum.mean.mean_signed_opening,
                sum.mean.mae_upper, sum.mean.mae_lower, sum.worst_p99, 100.0 * sum.worst_closed, sum.mean.lost);
    std::fflush(stdout);
  }
  if (!photo) std::printf("(no photo case: %s missing; install facedetect)\n", dvm::render::kSampleFacePhoto);
  std::printf("targets: >=100 px: width <= 1.0, opening <= 0.5, upper/lower <= 0.8, p99 opening <= 2, "
              "no lost; 40 px: width <= 1.0, opening <= 0.5; closed ok >= 95 %%\n\n");
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Peak resident set size of this process so far, MB.
double PeakRssMb() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

// `command` through the shell; its wall time in s (negative when it failed).
double TimeCommand(const std::string& command) {
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  const double seconds = Seconds(start);
  return status == 0 ? seconds : -1.0;
}

// A GRID clip looped `times` times, re-encoded as MPEG-1 like the original (a plain
// stream copy would damage a frame at every join).
std::string Looped(const fs::path& dir, const fs::path& clip, int times) {
  const std::string out = (dir / (clip.stem().string() + "_x" + std::to_string(times) + ".mpg")).string();
  const std::string command = "ffmpeg -v error -y -stream_loop " + std::to_string(times - 1) + " -i '" +
                              clip.string() + "' -an -c:v mpeg1video -q:v 2 -f mpeg '" + out + "'";
  if (std::system(command.c_str()) != 0) return {};
  return out;
}

void Speed(const fs::path& dir, int starts, int threads) {
  const fs::path grid = fs::path(DVM_SHARED_MEDIA) / "grid";
  if (!fs::exists(grid)) {
    std::printf("speed: no GRID clips at %s\n\n", grid.c_str());
    return;
  }
  std::vector<fs::path> clips;
  for (const auto& entry : fs::directory_iterator(grid)) {
    if (entry.path().extension() == ".mpg") clips.push_back(entry.path());
  }
  std::sort(clips.begin(), clips.end());
  std::printf("speed on GRID 360x288 (each clip looped 10x and re-encoded as MPEG-1, one decoding "
              "thread, best of 2 runs; %d start%s on %d thread%s)\n", starts, starts == 1 ? "" : "s", threads,
              threads == 1 ? "" : "s");
  std::printf("%-22s %7s | %10s %10s | %9s %9s %6s | %5s\n", "clip", "frames", "decode fps", "track fps",
              "mean ms", "max ms", "ratio", "lost");
  long all_frames = 0;
  double all_decode = 0.0, all_track = 0.0;
  for (const fs::path& original : clips) {
    const std::string looped = Looped(dir, original, 10);
    if (looped.empty()) continue;
    const fs::path clip = looped;
    double decode = 1e9, track = 1e9;
    dvm::tracking::TrackVideoResult best;
    for (int run = 0; run < 2; ++run) {
      const double d = TimeCommand("ffmpeg -v quiet -threads 1 -i '" + clip.string() + "' -an -f null -");
      if (d > 0) decode = std::min(decode, d);
      dvm::tracking::TrackVideoOptions options;
      options.input = clip.string();
      options.track_path = (dir / "speed.csv").string();
      options.keep_frames = false;
      options.starts = starts;
      options.threads = threads;
      const auto start = std::chrono::steady_clock::now();
      const auto result = dvm::tracking::TrackVideo(options);
      const double t = Seconds(start);
      if (t < track) {
        track = t;
        best = result;
      }
    }
    std::printf("%-22s %7ld | %10.0f %10.0f | %9.3f %9.3f %6.2f | %5ld\n", clip.filename().c_str(), best.frames,
                best.frames / decode, best.frames / track, best.mean_work_ms, best.max_fit_work_ms, decode / track,
                best.lost_frames);
    all_frames += best.frames;
    all_decode += decode;
    all_track += track;
    fs::remove(clip);
  }
  std::printf("all clips: decode %.0f fps, track end to end %.0f fps, ratio %.2f "
              "(targets: >= 1000 fps and ratio >= 0.25)\n", all_frames / all_decode, all_frames / all_track,
              all_decode / all_track);
  std::printf("(both include start-up: ffmpeg's process, the tracker's face cascade and first search; "
              "'mean ms' is the tracker's own work per frame, decoding excluded;\n"
              " 'max ms' its largest on a frame fitted from the last one, not the first frame's search for the "
              "mouth)\n\n");
}

void LiveAndMemory(const fs::path& dir, int starts, int threads) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "grid" / "bbaf2n.mpg";
  if (!fs::exists(clip)) {
    std::printf("live/memory: no GRID clip at %s\n\n", clip.c_str());
    return;
  }
  // Live: ffmpeg -re feeds a FIFO at 25 fps; the tracker reads it in live mode.
  const fs::path fifo = dir / "live.y4m";
  if (mkfifo(fifo.c_str(), 0600) == 0) {
    const std::string feeder = "ffmpeg -v quiet -re -i '" + clip.string() + "' -an -f yuv4mpegpipe -y '" +
                               fifo.string() + "' &";
    if (std::system(feeder.c_str()) == 0) {
      dvm::tracking::TrackVideoOptions options;
      options.input = fifo.string();
      options.source.live = true;
      options.keep_frames = false;
      options.starts = starts;
      options.threads = threads;
      const auto result = dvm::tracking::TrackVideo(options);
      std::printf("live 25 fps stream (ffmpeg -re → FIFO, y4m; %d start%s, %d thread%s): %ld frames tracked, "
                  "%ld dropped, %ld lost; work per frame mean %.3f ms, max %.3f ms (target < 5 ms); with the first "
                  "frame's search for the face, max %.3f ms\n",
                  starts, starts == 1 ? "" : "s", threads, threads == 1 ? "" : "s", result.frames,
                  result.source.frames_dropped, result.lost_frames, result.mean_work_ms, result.max_fit_work_ms,
                  result.max_work_ms);
    }
  }
  // Memory: peak RSS after a 3 s clip, then after the same clip looped 40× (2 min).
  const std::string long_clip = Looped(dir, clip, 40);
  auto track_once = [&](const std::string& input) {
    dvm::tracking::TrackVideoOptions options;
    options.input = input;
    options.track_path = (dir / "memory.csv").string();
    options.keep_frames = false;
    return dvm::tracking::TrackVideo(options).frames;
  };
  const long short_frames = track_once(clip.string());
  const double short_rss = PeakRssMb();
  if (!long_clip.empty()) {
    const long long_frames = track_once(long_clip);
    const double long_rss = PeakRssMb();
    std::printf("memory: peak RSS %.1f MB after %ld frames, %.1f MB after a further %ld frames (%.1f×); "
                "grows by %.3f MB (target: flat)\n\n", short_rss, short_frames, long_rss, long_frames,
                static_cast<double>(long_frames) / short_frames, long_rss - short_rss);
  }
}

}  // namespace

int main(int argc, char** argv) {
  dvm::media::SilenceLibavLog();  // x264's banner on every test video would bury the tables
  bool accuracy = false, interlaced = false, speed = false, live = false;
  std::string dump_dir;
  Case dump_case{};
  int frames = 150, seeds = 3, starts = 1, threads = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--accuracy") accuracy = true;
    else if (a == "--interlaced") interlaced = true;
    else if (a == "--speed") speed = true;
    else if (a == "--live") live = true;
    else if (a == "--frames" && i + 1 < argc) frames = std::atoi(argv[++i]);
    else if (a == "--seeds" && i + 1 < argc) seeds = std::atoi(argv[++i]);
    else if (a == "--starts" && i + 1 < argc) starts = std::clamp(std::atoi(argv[++i]), 1, dvm::tracking::kMaxStarts);
    else if (a == "--threads" && i + 1 < argc) threads = std::clamp(std::atoi(argv[++i]), 1, dvm::tracking::kMaxStarts);
    else if (a == "--dump" && i + 5 < argc) {
      dump_case.width_px = std::atof(argv[++i]);
      dump_case.style = std::string(argv[++i]) == "ellipses" ? DrawStyle::kEllipses : DrawStyle::kSplines;
      dump_case.noise = std::atof(argv[++i]);
      dump_case.blur = std::atof(argv[++i]);
      dump_dir = argv[++i];
    }
    else {
      std::fprintf(stderr, "usage: bench_tracking [--accuracy] [--interlaced] [--speed] [--live] [--frames N] "
                   "[--seeds N] [--starts N] [--threads N]\n");
      return 2;
    }
  }
  if (!dump_dir.empty()) {
    const char* seed = std::getenv("DVM_BENCH_SEED");
    const unsigned dump_seed = seed != nullptr ? static_cast<unsigned>(std::atoi(seed)) : 11u;
    const ErrorStats e = RunDrawn(dump_dir, dump_case, dump_seed, frames, true);
    std::printf("%s\n", e.Describe().c_str());
    return 0;
  }
  if (!accuracy && !interlaced && !speed && !live) accuracy = speed = live = true;
  interlaced = interlaced || accuracy;
  char pattern[] = "/tmp/dvm_bench_tracking_XXXXXX";
  const fs::path dir = mkdtemp(pattern);
  if (speed) Speed(dir, starts, threads);
  if (live) LiveAndMemory(dir, starts, threads);
  if (accuracy) Accuracy(dir, frames, seeds);
  if (interlaced) InterlacedAccuracy(dir, frames, seeds);
  if (accuracy) RenderedAccuracy(dir, frames, seeds);
  fs::remove_all(dir);
  return 0;
}
