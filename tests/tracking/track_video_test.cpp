#include "tracking/track_video.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/curve_csv.h"
#include "media/video_reader.h"
#include "tracking/drawn_mouth.h"
#include "tracking/lip_tracker.h"
#include "tracking/video_fixtures.h"

namespace dvm::tracking {
namespace {

namespace fs = std::filesystem;
using testing::DrawnMouth;
using testing::DrawOptions;
using testing::DrawStyle;
using testing::ScratchDir;

struct Rendered {
  std::vector<DrawnMouth> truth;
  std::vector<cv::Mat> frames;
  MouthRegionPx roi;
};

Rendered Render(double width_px, DrawStyle style, double noise, double blur, int frames, unsigned seed) {
  Rendered r;
  const int w = std::max(160, static_cast<int>(2.4 * width_px) & ~1);
  const int h = std::max(120, static_cast<int>(1.8 * width_px) & ~1);
  const cv::Point2d centre(0.5 * w + 0.37, 0.5 * h - 0.21);
  r.truth = testing::MouthSequence(frames, width_px, centre, seed);
  DrawOptions options;
  options.style = style;
  options.noise_sigma = noise;
  options.blur_sigma_px = blur;
  cv::RNG rng(seed);
  for (const DrawnMouth& m : r.truth) r.frames.push_back(testing::DrawMouthFrame(m, options, cv::Size(w, h), &rng));
  const cv::Rect roi = testing::MouthRoi(centre, width_px);
  r.roi = {roi.x, roi.y, roi.width, roi.height};
  return r;
}

std::vector<testing::TrackedMouth> Tracked(const io::Track& track) {
  std::vector<testing::TrackedMouth> out;
  for (const io::TrackFrame& f : track.frames) out.push_back({f.ok, f.values[0], f.values[1], f.values[2], f.values[3]});
  return out;
}

cv::Mat MatOf(media::VideoFrame& frame) { return cv::Mat(frame.height, frame.width, CV_8UC3, frame.pixels.data()); }

// r's frames written to dir/in.mp4 (H.264), and the options that track it, with r's mouth
// region, into dir/track.csv.
TrackVideoOptions WrittenClip(const Rendered& r, const fs::path& dir) {
  TrackVideoOptions options;
  options.input = (dir / "in.mp4").string();
  testing::WriteVideo(options.input, r.frames, 23);
  options.track_path = (dir / "track.csv").string();
  options.use_roi = true;
  options.roi = r.roi;
  return options;
}

testing::ErrorStats TrackRendered(const Rendered& r, const fs::path& dir, bool corner_tips = true) {
  TrackVideoOptions options = WrittenClip(r, dir);
  options.corner_tips = corner_tips;
  const TrackVideoResult result = TrackVideo(options);
  EXPECT_EQ(result.frames, static_cast<long>(r.frames.size()));
  return testing::CompareWithTruth(r.truth, Tracked(result.track));
}

TEST(TrackVideo, LargeNoisyCompressedMouthsMeetTheAccuracyTargets) {
  ScratchDir dir;
  for (DrawStyle style : {DrawStyle::kSplines, DrawStyle::kEllipses}) {
    const testing::ErrorStats e = TrackRendered(Render(110, style, 4.0, 0.8, 44, 21), dir.path());
    SCOPED_TRACE(e.Describe());
    EXPECT_EQ(e.lost, 0);
    EXPECT_LE(e.mae_opening, 0.5);
    EXPECT_LE(e.mae_width, 1.0);
    EXPECT_LE(e.mae_upper, 0.8);
    EXPECT_LE(e.mae_lower, 0.8);
    EXPECT_LE(e.p99_opening, 2.0);
    // Beyond the targets, what this clip gives now (0.13 / 0.07 px, bias +0.11 / +0.06):
    // teeth under the upper lip once made every open frame ~1 px too tall.
    EXPECT_LE(e.mae_opening, 0.25);
    EXPECT_LE(std::abs(e.mean_signed_opening), 0.25);
    EXPECT_GT(e.closed_frames, 10);
    EXPECT_GE(e.closed_ok_fraction, 0.95);
  }
}

TEST(TrackVideo, FortyPixelMouthsMeetTheAccuracyTargets) {
  ScratchDir dir;
  for (DrawStyle style : {DrawStyle::kSplines, DrawStyle::kEllipses}) {
    const testing::ErrorStats e = TrackRendered(Render(40, style, 2.0, 0.6, 70, 33), dir.path());
    SCOPED_TRACE(e.Describe());
    EXPECT_EQ(e.lost, 0);
    EXPECT_LE(e.mae_opening, 0.5);
    EXPECT_LE(e.mae_width, 1.0);
    EXPECT_GE(e.closed_ok_fraction, 0.95);
  }
}

// A 240 px mouth's pointed tips thin out over several px, where the skin beyond them scores
// below −1: counted from −1, their paler blurred pixels were lost and the width read ~1 px
// narrow (bench_tracking --accuracy: 1.21 px MAE over 6 seeds, 0.80 now). Single 40-frame
// clips range widely (0.5–1.2 px over seeds 11–20), so three are pooled: before, 1.22 px.
TEST(TrackVideo, LargePointedTipsMeetTheWidthTarget) {
  ScratchDir dir;
  double mae = 0.0, bias = 0.0;
  std::string described;
  for (unsigned seed : {12u, 13u, 14u}) {
    const Rendered r = Render(240, DrawStyle::kSplines, 6.0, 1.5, 40, seed);
    const testing::ErrorStats e = TrackRendered(r, dir.path());
    described += "seed " + std::to_string(seed) + ": " + e.Describe() + "\n";
    EXPECT_EQ(e.lost, 0);
    EXPECT_LE(e.mae_opening, 0.5);
    mae += e.mae_width / 3.0;
    bias += e.mean_signed_width / 3.0;
  }
  SCOPED_TRACE(described);
  EXPECT_LE(mae, 1.0);
  EXPECT_GT(bias, -0.6);
}

// Spline-drawn lips end in pointed tips that thin out below the lip score's reach: the
// template's own corners stop short of them ('visible' corners), the corner refinement
// extrapolates to the tip ('tip', the default, as the drawn truth measures).
TEST(TrackVideo, CornerTipsReachFurtherThanVisibleCorners) {
  ScratchDir dir;
  const Rendered r = Render(100, DrawStyle::kSplines, 2.0, 0.6, 30, 5);
  const testing::ErrorStats tip = TrackRendered(r, dir.path(), true);
  const testing::ErrorStats visible = TrackRendered(r, dir.path(), false);
  SCOPED_TRACE("tip: " + tip.Describe() + "\nvisible: " + visible.Describe());
  EXPECT_LE(tip.mae_width, 1.0);
  EXPECT_LT(visible.mean_signed_width, tip.mean_signed_width - 0.5);
  EXPECT_LT(std::abs(visible.mean_signed_width), 4.0);
  EXPECT_NEAR(visible.mae_opening, tip.mae_opening, 0.3);  // corners alone differ
}

TEST(TrackVideo, WritesTheTrackCsvAndAnOverlayVideo) {
  ScratchDir dir;
  const Rendered r = Render(60, DrawStyle::kSplines, 2.0, 0.6, 20, 4);
  TrackVideoOptions options = WrittenClip(r, dir.path());
  options.overlay_path = (dir.path() / "overlay.mp4").string();
  options.keep_frames = false;
  const TrackVideoResult result = TrackVideo(options);
  EXPECT_TRUE(result.track.frames.empty());
  const io::Track track = io::ReadTrack(options.track_path);
  ASSERT_EQ(track.frames.size(), 20u);
  EXPECT_EQ(track.parameters, (std::vector<std::string>{"width", "opening", "upper", "lower"}));
  EXPECT_EQ(track.extra_columns, (std::vector<std::string>{"centre_x_px", "centre_y_px", "angle_rad"}));
  // What was written is what was measured, and no frame grossly off (the accuracy targets
  // are the tests above and SixtyPixelSplineMouthsMeetTheWidthTarget below).
  for (size_t k = 0; k < track.frames.size(); ++k) {
    EXPECT_EQ(track.frames[k].frame, static_cast<long>(k));
    EXPECT_NEAR(track.frames[k].time_ms, 40.0 * k, 1e-6);
    EXPECT_TRUE(track.frames[k].ok);
    EXPECT_NEAR(track.frames[k].values[0], r.truth[k].width_px, 3.0);
    EXPECT_NEAR(track.frames[k].extra[0], r.truth[k].centre_x_px, 1.5);
  }
  auto overlay = media::OpenFrameSource(options.overlay_path, {});
  media::VideoFrame frame;
  int frames = 0;
  while (overlay->Next(&frame)) ++frames;
  EXPECT_EQ(frames, 20);
}

// 60 px spline-drawn lips through H.264, eight seeds: closed lips' thin blurred corner tips
// fall under the lip score's cut-off and read narrow; read by unmixing colours (see
// RefineCorner) the clips' mean width errors are 0.35–0.65 px (before, 0.43–1.05, and this
// test was disabled). A few closed frames still read 1.6–1.8 px narrow.
TEST(TrackVideo, SixtyPixelSplineMouthsMeetTheWidthTarget) {
  ScratchDir dir;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const Rendered r = Render(60, DrawStyle::kSplines, 2.0, 0.6, 20, seed);
    const TrackVideoOptions options = WrittenClip(r, dir.path());
    TrackVideo(options);
    const io::Track track = io::ReadTrack(options.track_path);
    ASSERT_EQ(track.frames.size(), r.truth.size());
    double error_sum = 0.0;
    for (size_t k = 0; k < track.frames.size(); ++k) {
      error_sum += std::fabs(track.frames[k].values[0] - r.truth[k].width_px);
      EXPECT_NEAR(track.frames[k].values[0], r.truth[k].width_px, 2.0) << "seed " << seed << ", frame " << k;
    }
    EXPECT_LE(error_sum / static_cast<double>(track.frames.size()), 1.0) << "seed " << seed;
  }
}

TEST(TrackVideo, NonVideoInputFailsAndLeavesNoOutput) {
  ScratchDir dir;
  const fs::path text = dir.path() / "words.txt";
  std::ofstream(text) << "no frames here\n";
  TrackVideoOptions options;
  options.input = text.string();
  options.track_path = (dir.path() / "track.csv").string();
  EXPECT_ANY_THROW(TrackVideo(options));
  EXPECT_FALSE(fs::exists(options.track_path));
}

// A mouth region beyond the frames is an error that names the file and the frame size, not
// a track of lost frames; nothing is written.
TEST(TrackVideo, ARegionBeyondTheFramesFailsAndLeavesNoOutput) {
  ScratchDir dir;
  const Rendered r = Render(60, DrawStyle::kSplines, 2.0, 0.6, 3, 4);  // 160×120 frames
  TrackVideoOptions options = WrittenClip(r, dir.path());
  for (const MouthRegionPx roi : {MouthRegionPx{1000, 1000, 50, 50}, MouthRegionPx{140, 20, 40, 30}}) {
    options.roi = roi;
    try {
      TrackVideo(options);
      ADD_FAILURE() << "no error for the region at " << roi.x << "," << roi.y;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("in.mp4"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("160×120"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(options.track_path));
  }
  options.roi = {100, 60, 60, 60};  // up to the frame's edge: fine
  EXPECT_EQ(TrackVideo(options).frames, 3);
}

TEST(TrackVideo, StartsOutsideOneToNineAreRefused) {
  TrackVideoOptions options;
  options.input = "in.mp4";
  std::string why;
  for (const int starts : {0, kMaxStarts + 1}) {
    options.starts = starts;
    EXPECT_FALSE(options.IsValid(&why)) << starts;
    EXPECT_NE(why.find("starts"), std::string::npos) << why;
    EXPECT_THROW(TrackVideo(options), std::invalid_argument);
  }
  options.starts = kMaxStarts;
  EXPECT_TRUE(options.IsValid(&why)) << why;
}

// GRID's lbax4n is one of the clips whose track moves with its start (the opening's r with
// the landmark net 0.75–0.96 over the face box moved by 2 px). Three starts report, frame by
// frame, the mean of three trackers run from the face box, 2 px left and 2 px right of it,
// and the centre of one of them.
TEST(TrackVideo, SeveralStartsReportTheMeanOfTracksFromMovedFaceBoxes) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "grid" / "lbax4n.mpg";
  if (!fs::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  TrackVideoOptions options;
  options.input = clip.string();
  options.starts = 3;
  const TrackVideoResult result = TrackVideo(options);
  ASSERT_EQ(result.track.frames.size(), 75u);
  EXPECT_EQ(result.lost_frames, 0);

  std::vector<LipTracker> trackers;
  for (const cv::Point offset : {cv::Point(0, 0), cv::Point(-2, 0), cv::Point(2, 0)}) {
    TrackerOptions tracker_options;
    tracker_options.start_offset_px = offset;
    trackers.emplace_back(tracker_options);
  }
  auto source = media::OpenFrameSource(clip.string(), {});
  media::VideoFrame frame;
  double most_apart = 0.0;
  for (const io::TrackFrame& row : result.track.frames) {
    ASSERT_TRUE(source->Next(&frame));
    const cv::Mat bgr = MatOf(frame);
    double opening = 0.0, width = 0.0, least = 1e9, most = -1e9;
    bool centre_of_one = false;
    for (LipTracker& tracker : trackers) {
      const MouthObservation seen = tracker.Track(bgr);
      ASSERT_TRUE(seen.ok);
      opening += seen.measures.opening_px / 3.0;
      width += seen.measures.width_px / 3.0;
      least = std::min(least, seen.measures.opening_px);
      most = std::max(most, seen.measures.opening_px);
      centre_of_one = centre_of_one || (seen.lips.centre_x_px == row.extra[0] && seen.lips.centre_y_px == row.extra[1]);
    }
    SCOPED_TRACE("frame " + std::to_string(row.frame));
    EXPECT_NEAR(row.values[1], opening, 1e-9);
    EXPECT_NEAR(row.values[0], width, 1e-9);
    EXPECT_TRUE(centre_of_one);
    most_apart = std::max(most_apart, most - least);
  }
  EXPECT_GT(most_apart, 1.0);  // the starts do move the track: the mean is not one track's

  // On three threads, the same track to the last digit.
  options.threads = 3;
  EXPECT_EQ(io::FormatTrack(TrackVideo(options).track), io::FormatTrack(result.track));
}

TEST(TrackVideo, CommandTracksAY4mStreamOnStandardInput) {
  ScratchDir dir;
  const Rendered r = Render(50, DrawStyle::kEllipses, 2.0, 0.6, 12, 8);
  const fs::path y4m = dir.path() / "in.y4m";
  std::ofstream(y4m, std::ios::binary) << testing::Y4mFromFrames(r.frames);
  const fs::path csv = dir.path() / "track.csv";
  const std::string roi = std::to_string(r.roi.x) + "," + std::to_string(r.roi.y) + "," +
                          std::to_string(r.roi.width) + "," + std::to_string(r.roi.height);
  const std::string command = std::string(DVM_BIN_DIR) + "/dvm track - -o " + csv.string() + " --roi " + roi +
                              " < " + y4m.string() + " 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const io::Track track = io::ReadTrack(csv.string());
  ASSERT_EQ(track.frames.size(), 12u);
  for (size_t k = 0; k < track.frames.size(); ++k) {
    EXPECT_TRUE(track.frames[k].ok);
    EXPECT_NEAR(track.frames[k].values[1], r.truth[k].opening_px, 1.0);
  }
  // Read as live, the summary gives the work a frame took against the frame interval.
  const fs::path said = dir.path() / "said.txt";
  const std::string live = std::string(DVM_BIN_DIR) + "/dvm track - --live -o " + csv.string() + " --roi " + roi +
                           " < " + y4m.string() + " 2>" + said.string();
  ASSERT_EQ(std::system(live.c_str()), 0) << live;
  const std::string summary = io::ReadFile(said.string());
  EXPECT_NE(summary.find("(live); tracking work "), std::string::npos) << summary;
  EXPECT_NE(summary.find("a fitted frame's at most "), std::string::npos) << summary;
  const std::string bad = std::string(DVM_BIN_DIR) + "/dvm track - -o " + csv.string() +
                          " --roi 1,2,3 < /dev/null 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);  // usage error
}

TEST(TrackVideo, NeverLosesTheMouthOnGrid) {
  const fs::path grid = fs::path(DVM_SHARED_MEDIA) / "grid";
  if (!fs::exists(grid)) GTEST_SKIP() << "no shared media at " << grid;
  int clips = 0;
  for (const auto& entry : fs::directory_iterator(grid)) {
    if (entry.path().extension() != ".mpg") continue;
    TrackVideoOptions options;
    options.input = entry.path().string();
    const TrackVideoResult result = TrackVideo(options);
    SCOPED_TRACE(entry.path().filename().string());
    EXPECT_EQ(result.frames, 75);
    EXPECT_EQ(result.lost_frames, 0);
    EXPECT_EQ(result.implausible_starts, 0);
    double widest = 0.0, narrowest = 1e9, most_open = 0.0, least_open = 1e9;
    for (const io::TrackFrame& f : result.track.frames) {
      widest = std::max(widest, f.values[0]);
      narrowest = std::min(narrowest, f.values[0]);
      most_open = std::max(most_open, f.values[1]);
      least_open = std::min(least_open, f.values[1]);
    }
    EXPECT_GT(narrowest, 22.0);  // GRID mouths are about 40 px wide
    EXPECT_LT(widest, 65.0);
    EXPECT_GT(most_open, 4.0);   // every sentence opens the mouth …
    EXPECT_LT(least_open, 2.0);  // … and closes it at least once (silence, b/p/m)
    ++clips;
  }
  EXPECT_EQ(clips, 11);
}

// GRID's lwbsza cut 6 px narrower and shorter (2 px off the top), as `compare.py --crops`
// cuts it. The lips' own start there is unsure (confidence 0.50), so the blob grown for a
// shadowed upper lip is tried too, and it fitted a template taller than wide, more
// confident (0.63): the whole clip was tracked so, its lips 0.84–1.39 of its width thick
// (the median 1.23; the landmark net's 0.29–0.36) and 29 px wide. Starts that shaped are
// no longer taken while a plausible one is confident enough: the lips are 0.35–0.64 of the
// width thick (median 0.50) and 35 px wide (the net's 33).
TEST(TrackVideo, DoesNotStartOnATemplateTallerThanAnyMouth) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "grid" / "lwbsza.mpg";
  if (!fs::exists(clip) || std::system("ffmpeg -version > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no shared media or no ffmpeg";
  }
  ScratchDir dir;
  const fs::path cut = dir.path() / "cut.mp4";
  const std::string command = "ffmpeg -nostdin -v error -y -i '" + clip.string() +
                              "' -vf crop=iw-6:ih-6:0:2 -c:v libx264 -crf 12 -an '" + cut.string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  TrackVideoOptions options;
  options.input = cut.string();
  const TrackVideoResult result = TrackVideo(options);
  ASSERT_EQ(result.frames, 75);
  EXPECT_EQ(result.lost_frames, 0);
  std::vector<double> thickness, width;
  for (const io::TrackFrame& f : result.track.frames) {
    thickness.push_back((f.values[2] + f.values[3] - f.values[1]) / f.values[0]);
    width.push_back(f.values[0]);
  }
  std::sort(thickness.begin(), thickness.end());
  std::sort(width.begin(), width.end());
  EXPECT_LT(thickness.back(), 0.8);
  EXPECT_LT(thickness[thickness.size() / 2], 0.6);
  EXPECT_GT(width[width.size() / 2], 32.0);
}

// GRID's bbaf2n stored another way by ffmpeg (each command's `{in}` and `{out}` the files
// it reads and writes, the first reading the clip), tracked, against the clip itself:
// frames, lost frames and the mean absolute differences of width, opening and centre.
struct Restored {
  int frames = 0, lost = 0;
  double width = 0.0, opening = 0.0, centre_x = 0.0, centre_y = 0.0;
};
std::optional<Restored> TrackRestoredGrid(const std::vector<std::string>& commands) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "grid" / "bbaf2n.mpg";
  if (!fs::exists(clip) || std::system("ffmpeg -version > /dev/null 2>&1") != 0) return std::nullopt;
  ScratchDir dir;
  fs::path in = clip;
  for (size_t k = 0; k < commands.size(); ++k) {
    const fs::path out = dir.path() / ("step" + std::to_string(k) + ".mp4");
    std::string command = commands[k];
    command.replace(command.find("{in}"), 4, "'" + in.string() + "'");
    command.replace(command.find("{out}"), 5, "'" + out.string() + "'");
    command = "ffmpeg -nostdin -v error -y " + command;
    if (std::system(command.c_str()) != 0) {
      ADD_FAILURE() << command;
      return Restored{};
    }
    in = out;
  }
  TrackVideoOptions options;
  options.input = clip.string();
  const TrackVideoResult upright = TrackVideo(options);
  options.input = in.string();
  const TrackVideoResult result = TrackVideo(options);
  Restored r;
  r.frames = result.frames;
  r.lost = result.lost_frames;
  const size_t n = std::min(result.track.frames.size(), upright.track.frames.size());
  for (size_t k = 0; k < n; ++k) {
    const io::TrackFrame& a = result.track.frames[k];
    const io::TrackFrame& b = upright.track.frames[k];
    r.width += std::abs(a.values[0] - b.values[0]) / static_cast<double>(n);
    r.opening += std::abs(a.values[1] - b.values[1]) / static_cast<double>(n);
    r.centre_x += std::abs(a.extra[0] - b.extra[0]) / static_cast<double>(n);
    r.centre_y += std::abs(a.extra[1] - b.extra[1]) / static_cast<double>(n);
  }
  return r;
}

// A clip as a phone stores a portrait recording: frames on their side, and a display
// matrix that turns them upright (here bbaf2n turned a quarter counter-clockwise and
// re-encoded, tagged to be turned back). Before the reader honoured the matrix the face lay
// on its side and every frame was lost; now it tracks as the upright clip does.
TEST(TrackVideo, TracksAClipStoredOnItsSideAsItIsShown) {
  // (ffmpeg 5.1 writes the tag as a display matrix only when it copies the stream.)
  const std::optional<Restored> r = TrackRestoredGrid(
      {"-i {in} -vf transpose=cclock -an -c:v libx264 -crf 12 {out}", "-i {in} -c copy -metadata:s:v:0 rotate=-90 {out}"});
  if (!r) GTEST_SKIP() << "no shared media or no ffmpeg";
  ASSERT_EQ(r->frames, 75);
  EXPECT_EQ(r->lost, 0);
  // The re-encoding alone moves the measures a little (measured, on average: width 0.72
  // px, opening 0.46, centre 0.17 and 0.38).
  EXPECT_LT(r->width, 2.0);
  EXPECT_LT(r->opening, 1.5);
  EXPECT_LT(r->centre_x, 1.0);  // the same place in the upright frame
  EXPECT_LT(r->centre_y, 1.0);
}

// Pixels that are not square (DV, HDV, some broadcast video): here bbaf2n squeezed to 270
// of its 360 columns and tagged 4:3, as an anamorphic recording stores it. Read as stored,
// the mouth was 8.7 px (a quarter) narrower than in the clip itself and as tall; resampled
// to square pixels it reads as the clip does.
TEST(TrackVideo, MeasuresAClipWithPixelsWiderThanTallInSquarePixels) {
  const std::optional<Restored> r =
      TrackRestoredGrid({"-i {in} -vf scale=270:288,setsar=4/3 -an -c:v libx264 -crf 12 {out}"});
  if (!r) GTEST_SKIP() << "no shared media or no ffmpeg";
  ASSERT_EQ(r->frames, 75);
  EXPECT_EQ(r->lost, 0);
  // Measured: width 0.72 px, opening 0.40, centre 0.24 and 0.57 on average.
  EXPECT_LT(r->width, 2.0);
  EXPECT_LT(r->opening, 1.5);
  EXPECT_LT(r->centre_x, 1.0);
  EXPECT_LT(r->centre_y, 1.0);
}

// Interlaced video (DV, broadcast, older camcorders) weaves two moments into each frame,
// its fields 20 ms apart, and a moving mouth's two fields comb its edges. Here 120 px
// spline mouths drawn as 50 frames a second, woven by ffmpeg into half as many interlaced
// frames (the top field from the even frames). Read as stored (--deinterlace off), the
// opening's MAE was 1.42 px and its 99th percentile 8.3 (targets 0.5 and 2), the lower lip
// 1.03; deinterlaced by bwdif (the default) every target is met at the top field's moment
// (measured: opening 0.11, p99 0.88, width 0.56), and one frame per field (--deinterlace
// fields) meets them at every drawn moment (opening 0.15, p99 1.08, width 0.67), its
// overlay a frame per field.
TEST(TrackVideo, TracksInterlacedVideoAsItsFieldsShowIt) {
  if (std::system("ffmpeg -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg not installed";
  const Rendered r = Render(120.0, DrawStyle::kSplines, 3.0, 1.0, 104, 21);
  ScratchDir dir;
  TrackVideoOptions options = WrittenClip(r, dir.path());
  const fs::path interlaced = dir.path() / "interlaced.mp4";
  const std::string weave = "ffmpeg -nostdin -v error -y -i '" + options.input +
                            "' -vf tinterlace=mode=interleave_top -flags +ildct+ilme -c:v libx264 -crf 18 "
                            "-x264-params tff=1 '" + interlaced.string() + "'";
  ASSERT_EQ(std::system(weave.c_str()), 0) << weave;
  options.input = interlaced.string();
  std::vector<DrawnMouth> top_fields;
  for (size_t k = 0; k < r.truth.size(); k += 2) top_fields.push_back(r.truth[k]);
  for (const media::Deinterlace mode : {media::Deinterlace::kOff, media::Deinterlace::kFrames, media::Deinterlace::kFields}) {
    options.source.deinterlace = mode;
    const bool fields = mode == media::Deinterlace::kFields;
    options.overlay_path = fields ? (dir.path() / "overlay.mp4").string() : "";
    const TrackVideoResult result = TrackVideo(options);
    const testing::ErrorStats e = testing::CompareWithTruth(fields ? r.truth : top_fields, Tracked(result.track));
    SCOPED_TRACE(e.Describe());
    ASSERT_EQ(result.frames, static_cast<long>(fields ? r.truth.size() : top_fields.size()));
    EXPECT_EQ(e.lost, 0);
    if (mode == media::Deinterlace::kOff) {
      EXPECT_GT(e.mae_opening, 0.5);
      EXPECT_GT(e.p99_opening, 2.0);
      continue;
    }
    EXPECT_LE(e.mae_opening, 0.5);
    EXPECT_LE(e.p99_opening, 2.0);
    EXPECT_LE(e.mae_width, 1.0);
    EXPECT_LE(e.mae_upper, 0.8);
    EXPECT_LE(e.mae_lower, 0.8);
  }
  // The overlay has a frame per field, at twice the interlaced frame rate.
  auto woven = media::OpenFrameSource(interlaced.string(), media::FrameSourceOptions{});
  auto overlay = media::OpenFrameSource((dir.path() / "overlay.mp4").string(), media::FrameSourceOptions{});
  EXPECT_NEAR(overlay->nominal_fps(), 2.0 * woven->nominal_fps(), 0.01);
  media::VideoFrame frame;
  size_t count = 0;
  while (overlay->Next(&frame)) ++count;
  EXPECT_EQ(count, r.truth.size());
}

// A clear gap's lower edge is read from the colour steps met coming up from the lower lip;
// the scan started so near the lip's outer edge that at GRID's 40 px that edge's own blur
// was the first step met, and the whole lower lip read as gap (brbk7n frame 31 by eye:
// 22.7 px where the gap is about 10; the landmark net reads 13.2). Base → now on these
// frames: brbk7n 16.5–22.7 → 9.5–13.7, sbia1a 13.0–13.4 → 6.0–6.3, lbbc2a 19.7 → 10.3.
TEST(TrackVideo, GridLowerLipIsNotReadAsGap) {
  const fs::path grid = fs::path(DVM_SHARED_MEDIA) / "grid";
  if (!fs::exists(grid)) GTEST_SKIP() << "no shared media at " << grid;
  struct Case {
    const char* clip;
    std::vector<int> frames;
    double most;
  };
  for (const Case& c : {Case{"brbk7n.mpg", {29, 30, 31, 32, 45, 46, 47}, 15.0},
                        Case{"sbia1a.mpg", {45, 46}, 9.0}, Case{"lbbc2a.mpg", {8}, 14.0}}) {
    TrackVideoOptions options;
    options.input = (grid / c.clip).string();
    const TrackVideoResult result = TrackVideo(options);
    for (const int k : c.frames) {
      ASSERT_LT(static_cast<size_t>(k), result.track.frames.size());
      EXPECT_LT(result.track.frames[k].values[1], c.most) << c.clip << " frame " << k;
      EXPECT_GT(result.track.frames[k].values[1], 4.0) << c.clip << " frame " << k;
    }
  }
}

// The tips reach beyond the lip colour by what blur can hide, and each frame starts from the
// template's own corners: fed back, and unbounded on the skin's fold beyond a real mouth's
// corner, they drifted out frame after frame (lbbc2a 10.4 px wider on average, 19.5 at
// most; 68-point landmarks put GRID corners near the lip colour's end). The widest frames
// are lbbc2a's closed rest, whose dark seam runs on past the lips' corners: up to 3.8 px.
TEST(TrackVideo, CornerTipsStayNearTheLipColoursEndOnGrid) {
  const fs::path grid = fs::path(DVM_SHARED_MEDIA) / "grid";
  if (!fs::exists(grid)) GTEST_SKIP() << "no shared media at " << grid;
  for (const char* clip : {"lbbc2a.mpg", "sbia1a.mpg", "lbax4n.mpg"}) {
    SCOPED_TRACE(clip);
    TrackVideoOptions options;
    options.input = (grid / clip).string();
    const TrackVideoResult tips = TrackVideo(options);
    options.corner_tips = false;
    const TrackVideoResult visible = TrackVideo(options);
    ASSERT_EQ(tips.track.frames.size(), visible.track.frames.size());
    double sum = 0.0, widest = 0.0;
    for (size_t k = 0; k < tips.track.frames.size(); ++k) {
      const double wider = tips.track.frames[k].values[0] - visible.track.frames[k].values[0];
      sum += wider;
      widest = std::max(widest, wider);
    }
    EXPECT_LT(sum / static_cast<double>(tips.track.frames.size()), 2.5);
    EXPECT_LT(widest, 4.0);
  }
}

// A search for the mouth on pcavs_00015's frame 24 (the head turned, a pale upper lip, the
// lower lip's lit top as bright as the skin) fitted the lip-coloured blob with one corner
// on the upper lip's middle and the other on the chin: 0.96 rad from the lips, confidence
// 0.60 (a track searching there after a loss went on turned by a radian). A start turned
// that far is not taken; the next candidate lies on the lips. The 68-point landmark net
// puts this frame's corners at (65.6, 112.2) and (97.1, 116.5): midpoint (81.3, 114.4),
// 0.14 rad.
TEST(LipTracker, AStartTurnedOnItsSideIsNotTaken) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "faces" / "pcavs_00015.mp4";
  if (!fs::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  auto source = media::OpenFrameSource(clip.string(), {});
  media::VideoFrame frame;
  for (int k = 0; k <= 24; ++k) ASSERT_TRUE(source->Next(&frame)) << "frame " << k;
  LipTracker tracker{TrackerOptions{}};
  const MouthObservation seen = tracker.Track(MatOf(frame));
  ASSERT_TRUE(seen.searched);
  ASSERT_TRUE(seen.ok);
  EXPECT_NEAR(seen.lips.angle_rad, 0.14, 0.2);
  EXPECT_NEAR(seen.lips.centre_x_px, 81.3, 3.0);
  EXPECT_NEAR(seen.lips.centre_y_px, 114.4, 3.0);
}

// GRID's lbax4n has a shadow under its lower lip that scores as lip: the template's lower
// edge lies at its foot, by eye 3 px and more below where the lip's colour ends (on frame
// 60 the lip's chroma ends at 12.5 px below the corner line, the template's edge at 19.1).
// The lower reported is moved up by the lip's chroma edge, as a mean adapted over the
// track: by 1.7–3.1 px from frame 20 on (frame by frame, by 0 to 8.2).
TEST(LipTracker, ReportsTheLowerLipAboveTheShadowUnderIt) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "grid" / "lbax4n.mpg";
  if (!fs::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  auto source = media::OpenFrameSource(clip.string(), {});
  LipTracker tracker{TrackerOptions{}};
  media::VideoFrame frame;
  double least = 1e9, most = -1e9;
  for (int k = 0; source->Next(&frame); ++k) {
    const MouthObservation seen = tracker.Track(MatOf(frame));
    ASSERT_TRUE(seen.ok) << "frame " << k;
    if (k < 20) continue;
    const double up = seen.lips.outer_lower_px - seen.measures.lower_px;
    least = std::min(least, up);
    most = std::max(most, up);
  }
  EXPECT_GT(least, 1.0);
  EXPECT_LT(most - least, 2.0);
}

// GRID's swiz3n shows its upper teeth on frames 41–44 (the landmark net: 11–13 px open).
// The fit had slid onto the lower lip there, its corner line through that lip's middle: on
// frame 42, 5.7 px of template above the line and 10.1 below, a 1.4 px upper lip over a
// 14.4 px lower one. The raised tops over teeth were tried only for an upper height under
// 0.35 of the lower, so not there, and the teeth read as closed lips (0 px). Tried on the
// lips' thicknesses they are taken in: 2.8–4.6 px.
TEST(LipTracker, TeethAboveAFitSlidOntoTheLowerLipOpenTheMouth) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "grid" / "swiz3n.mpg";
  if (!fs::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  auto source = media::OpenFrameSource(clip.string(), {});
  LipTracker tracker{TrackerOptions{}};
  media::VideoFrame frame;
  for (int k = 0; k <= 44 && source->Next(&frame); ++k) {
    const MouthObservation seen = tracker.Track(MatOf(frame));
    ASSERT_TRUE(seen.ok) << "frame " << k;
    if (k >= 41) {
      EXPECT_GT(seen.measures.opening_px, 2.0) << "frame " << k;
    }
  }
}

// On pcavs_741400104 cut 6 px narrower and shorter (at 2, 0; compare.py's second crop,
// here in memory) every start candidate fits the dark gap between the pale lips as the
// lips, and so do lips drawn around that gap (LipTracker::Start). By default that frame is
// passed over (lost, to be tracked backwards from a later start). Once the searches that
// may pass over such a start are spent (here none), the most confident is taken for want
// of a better one, and the observation says so, so that `dvm track` can tell the user to
// check the overlay. (No GRID clip starts so: TrackVideo.NeverLosesTheMouthOnGrid.)
TEST(LipTracker, SaysWhenItStartedFromAFitShapedAsNoMouth) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "faces" / "pcavs_741400104.mp4";
  if (!fs::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  auto source = media::OpenFrameSource(clip.string(), {});
  media::VideoFrame frame;
  ASSERT_TRUE(source->Next(&frame));
  const cv::Rect cut(2, 0, frame.width - 6, frame.height - 6);
  const MouthObservation passed = LipTracker{TrackerOptions{}}.Track(MatOf(frame)(cut).clone());
  EXPECT_TRUE(passed.searched);
  EXPECT_FALSE(passed.ok);
  EXPECT_FALSE(passed.implausible_start);
  TrackerOptions options;
  options.implausible_start_searches = 0;
  LipTracker tracker(options);
  const MouthObservation seen = tracker.Track(MatOf(frame)(cut).clone());
  ASSERT_TRUE(seen.searched);
  ASSERT_TRUE(seen.ok);
  EXPECT_TRUE(seen.implausible_start);
  EXPECT_LT(ClosedLipsShare(seen.lips), 0.15);
  ASSERT_TRUE(source->Next(&frame));
  const MouthObservation next = tracker.Track(MatOf(frame)(cut).clone());
  EXPECT_FALSE(next.implausible_start);  // only the frame that started it
}

// pcavs_00015's first frame is wide open (the 68-point landmark net: 13.6 px), and its
// best start fits the upper lip and the dark mouth but no lower lip (0.9 px below the
// corner line, 0.06 of the width thick at the middle; the net's lower lip is 15.1 px).
// It used to be taken, and the clip tracked from it. Now such a start is passed over and
// the mouth searched for again every few frames until a start has a lower lip (frame 10),
// and the frames before are tracked backwards from there. Over compare.py's eight crops
// the opening's r against the net went 0.39 → 0.60.
TEST(LipTracker, PassesOverAStartWithoutALowerLip) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "faces" / "pcavs_00015.mp4";
  if (!fs::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  auto source = media::OpenFrameSource(clip.string(), {});
  media::VideoFrame frame;
  ASSERT_TRUE(source->Next(&frame));
  TrackerOptions take_any;
  take_any.implausible_start_searches = 0;
  const MouthObservation taken = LipTracker(take_any).Track(MatOf(frame));
  ASSERT_TRUE(taken.ok);
  EXPECT_TRUE(taken.implausible_start);
  EXPECT_LT(LowerLipShare(taken.lips), kThinnestStartLowerLip);

  LipTracker tracker{TrackerOptions{}};
  MouthObservation seen = tracker.Track(MatOf(frame));
  EXPECT_TRUE(seen.searched);
  EXPECT_FALSE(seen.ok);
  int started = -1;
  for (int k = 1; k < 40 && started < 0 && source->Next(&frame); ++k) {
    seen = tracker.Track(MatOf(frame));
    EXPECT_FALSE(seen.implausible_start) << "frame " << k;
    if (seen.ok && !seen.searched) ADD_FAILURE() << "frame " << k << " tracked before a start";
    if (seen.ok && seen.searched) started = k;
  }
  ASSERT_GT(started, 0) << "no start in 40 frames";
  EXPECT_GE(LowerLipShare(seen.lips), kThinnestStartLowerLip);
  // On the whole clip the frames before the start are tracked backwards from there.
  TrackVideoOptions options;
  options.input = clip.string();
  const TrackVideoResult result = TrackVideo(options);
  EXPECT_EQ(result.implausible_starts, 0);
  EXPECT_GE(result.backward_frames, started - 3);
  EXPECT_LE(result.lost_frames, 3);
}

// When a start shaped as no mouth has been taken (here with no searches to pass it over),
// the mouth is still searched for every few frames while the track follows it, and the
// first start shaped as a mouth takes over. On pcavs_00015 cut as compare.py's (2, 0) crop
// (in memory), the face is found on frame 5, whose start has no lower lip (0.05 of the
// width); frame 10's has one.
TEST(LipTracker, SearchesAgainWhileItTracksFromAStartShapedAsNoMouth) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "faces" / "pcavs_00015.mp4";
  if (!fs::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  auto source = media::OpenFrameSource(clip.string(), {});
  media::VideoFrame frame;
  TrackerOptions options;
  options.implausible_start_searches = 0;
  LipTracker tracker(options);
  int taken_at = -1, restarted = -1;
  for (int k = 0; k < 40 && restarted < 0 && source->Next(&frame); ++k) {
    const cv::Rect cut(2, 0, frame.width - 6, frame.height - 6);
    const MouthObservation seen = tracker.Track(MatOf(frame)(cut).clone());
    if (seen.implausible_start) {
      EXPECT_LT(taken_at, 0) << "frame " << k << ": taken twice";
      taken_at = k;
    } else if (taken_at >= 0) {
      EXPECT_TRUE(seen.ok) << "frame " << k;
      // A search that found no start shaped as a mouth leaves the track as it was.
      if (seen.searched && PlausibleStart(seen.lips)) restarted = k;
    }
  }
  ASSERT_GE(taken_at, 0) << "no start shaped as no mouth was taken";
  EXPECT_GT(restarted, taken_at) << "no start shaped as a mouth took over";
  EXPECT_LE(restarted - taken_at, 3 * options.search_interval_frames);
}

// On pcavs_741400104's first frame, whole, every candidate fitted the dark gap between the
// pale lips as the lips (0.03–0.10 of the width thick), 51.9 px wide and 8.0 px tall where
// the 68-point landmark net puts the mouth 45.8 px wide and 18.1 tall. Lips drawn around
// the gap give a start shaped as a mouth: 44.8 wide and 17.4 tall, its lips 0.31 of the
// width thick (the net's 0.29), and the observation does not say it is misshapen.
TEST(LipTracker, DrawsLipsAroundAGapTakenForThem) {
  const fs::path clip = fs::path(DVM_SHARED_MEDIA) / "faces" / "pcavs_741400104.mp4";
  if (!fs::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  auto source = media::OpenFrameSource(clip.string(), {});
  media::VideoFrame frame;
  ASSERT_TRUE(source->Next(&frame));
  LipTracker tracker{TrackerOptions{}};
  const MouthObservation seen = tracker.Track(MatOf(frame));
  ASSERT_TRUE(seen.searched);
  ASSERT_TRUE(seen.ok);
  EXPECT_FALSE(seen.implausible_start);
  EXPECT_NEAR(seen.measures.width_px, 45.8, 2.5);
  const double height = seen.lips.outer_upper_px + seen.lips.outer_lower_px;
  EXPECT_NEAR(height, 18.1, 3.0);
  EXPECT_GT(ClosedLipsShare(seen.lips), kThinnestStartLips);
}

// A frame with no mouth in it while tracking (here a frame of bare skin between drawn
// mouths: a hand before the face, a cut) fits with no confidence. It is lost, and the
// next frame is fitted from the last good fit. Before, the fit was reported as measured
// (ok, 98 px wide and 127 px open on a 60 px mouth at the same spot in a rendered video)
// and the next frames fitted from it, some of them still at confidence 0.
TEST(LipTracker, AFrameWithoutAMouthIsLostAndTheNextFittedFromTheLastGoodOne) {
  const Rendered r = Render(60.0, DrawStyle::kSplines, 2.0, 0.7, 12, 5);
  TrackerOptions options;
  options.roi = cv::Rect(r.roi.x, r.roi.y, r.roi.width, r.roi.height);
  LipTracker tracker(options);
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(tracker.Track(r.frames[k]).ok) << "frame " << k;
  const cv::Mat bare(r.frames[0].size(), CV_8UC3, cv::Scalar(120, 150, 200));
  const MouthObservation hidden = tracker.Track(bare);
  EXPECT_FALSE(hidden.ok);
  EXPECT_LT(hidden.confidence, options.lost_confidence);
  for (int k = 6; k < 12; ++k) {
    const MouthObservation seen = tracker.Track(r.frames[k]);
    ASSERT_TRUE(seen.ok) << "frame " << k;
    EXPECT_FALSE(seen.searched) << "frame " << k;  // the track was not lost
    EXPECT_NEAR(seen.measures.width_px, r.truth[k].width_px, 1.5) << "frame " << k;
    EXPECT_NEAR(seen.measures.opening_px, r.truth[k].opening_px, 1.5) << "frame " << k;
  }
}

}  // namespace
}  // namespace dvm::tracking
