#include "render/video_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "../io/temp_dir.h"
#include "av_probe.h"
#include "io/atomic_file.h"
#include "io/curve_csv.h"
#include "io/labels.h"
#include "model/pinyin.h"

namespace dvm::render {
namespace {

RenderOptions Small() {
  RenderOptions o;
  o.scene.width_px = 160;
  o.scene.height_px = 120;
  o.scene.mouth_width_px = 50.0;
  return o;
}

model::Timeline Utterance() {
  return model::LayOutSyllables(model::ParsePinyinList("ba1 ma3 a1"), model::SyllableTiming{});
}

size_t Column(const io::Track& track, const std::string& name) {
  for (size_t k = 0; k < track.extra_columns.size(); ++k) {
    if (track.extra_columns[k] == name) return k;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(RenderVideo, TruthAgreesWithSynthesisOfTheSameModelAndLabels) {
  testing::TempDir dir;
  const model::VisemeModel model = model::DefaultModel();
  io::WriteLabels(dir.File("u.TextGrid"), Utterance());
  const model::Timeline timeline = io::ReadLabels(dir.File("u.TextGrid"));
  const auto times = FrameTimesMs(model::TimelineEndMs(timeline), media::FrameRate{25, 1});
  ASSERT_EQ(times.size(), static_cast<size_t>(std::floor(model::TimelineEndMs(timeline) / 40.0)) + 1);
  const RenderReport report = RenderVideo(FrameCurvesFromModel(model, timeline, times), nullptr, Small(),
                                          dir.File("u.mp4"), dir.File("u.truth.csv"));
  EXPECT_EQ(report.clamped_frames, 0);
  const io::Track truth = io::ReadTrack(dir.File("u.truth.csv"));
  const model::Curves expected = model::Synthesize(model, timeline, times);
  ASSERT_EQ(truth.frames.size(), times.size());
  ASSERT_EQ(truth.parameters, model::DefaultParameters());
  const size_t mw0 = Column(truth, "mw0_px");
  double opening_range = 0.0;
  for (size_t i = 0; i < times.size(); ++i) {
    const io::TrackFrame& f = truth.frames[i];
    EXPECT_EQ(f.frame, static_cast<long>(i));
    EXPECT_DOUBLE_EQ(f.time_ms, times[i]);
    for (size_t p = 0; p < 4; ++p) {
      const double mw = f.extra[Column(truth, truth.parameters[p] + "_mw")];
      EXPECT_NEAR(mw, expected.values[p][i], 1e-9) << truth.parameters[p] << " at frame " << i;
      EXPECT_NEAR(f.values[p], mw * f.extra[mw0], 1e-9);
    }
    opening_range = std::max(opening_range, expected.values[1][i]);
  }
  EXPECT_GT(opening_range, 0.3);  // the utterance really opens the mouth
}

TEST(RenderVideo, TruthAgreesWithTheSynthCommand) {
  const std::string synth = std::string(DVM_BIN_DIR) + "/dvm-synth";
  if (!std::filesystem::exists(synth)) GTEST_SKIP() << synth << " is not built";
  testing::TempDir dir;
  io::WriteLabels(dir.File("u.TextGrid"), Utterance());
  const std::string command = synth + " --labels " + dir.File("u.TextGrid") + " --fps 25 -o " + dir.File("s.csv");
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const model::Curves synthesised = io::ReadCurves(dir.File("s.csv"));
  const model::Timeline timeline = io::ReadLabels(dir.File("u.TextGrid"));
  const auto times = FrameTimesMs(model::TimelineEndMs(timeline), media::FrameRate{25, 1});
  RenderVideo(FrameCurvesFromModel(model::DefaultModel(), timeline, times), nullptr, Small(), dir.File("u.mp4"),
              dir.File("t.csv"));
  const io::Track truth = io::ReadTrack(dir.File("t.csv"));
  ASSERT_EQ(synthesised.times_ms.size(), truth.frames.size());
  for (size_t i = 0; i < truth.frames.size(); ++i) {
    ASSERT_NEAR(synthesised.times_ms[i], truth.frames[i].time_ms, 1e-6);
    for (size_t p = 0; p < 4; ++p) {
      EXPECT_NEAR(truth.frames[i].extra[Column(truth, truth.parameters[p] + "_mw")], synthesised.values[p][i], 1e-8);
    }
  }
}

TEST(RenderVideo, VideoHasEveryFrameAtItsTimeAndTheWholeSoundtrack) {
  testing::TempDir dir;
  media::AudioTrack audio;
  audio.sample_rate_hz = 16000;
  for (int i = 0; i < 16000 * 2 + 1234; ++i) audio.samples.push_back(0.2f * std::sin(i * 0.07));
  const model::Timeline timeline = Utterance();  // 1.75 s: the audio is longer
  const auto times = FrameTimesMs(std::max(model::TimelineEndMs(timeline), audio.duration_ms()),
                                  media::FrameRate{25, 1});
  const RenderReport report = RenderVideo(FrameCurvesFromModel(model::DefaultModel(), timeline, times), &audio,
                                          Small(), dir.File("v.mp4"), dir.File("v.csv"));
  const testing::ProbedVideo v = testing::ProbeVideo(dir.File("v.mp4"));
  EXPECT_EQ(report.frames, 52);  // 0, 40, …, 2040 ms: the last frame before 2.077 s
  ASSERT_EQ(v.video_pts.size(), times.size());
  for (size_t i = 0; i < v.video_pts.size(); ++i) {
    EXPECT_EQ(v.video_pts[i] * v.time_base_num * 25, static_cast<std::int64_t>(i) * v.time_base_den);
  }
  EXPECT_TRUE(v.has_audio);
  EXPECT_EQ(v.audio_rate_hz, 16000);
  EXPECT_EQ(v.audio_samples, static_cast<std::int64_t>(audio.samples.size()));
}

TEST(RenderVideo, IdenticalSeedsGiveIdenticalFiles) {
  testing::TempDir dir;
  RenderOptions options = Small();
  options.scene.noise_sigma = 2.0;
  options.scene.blur_sigma_px = 0.6;
  options.scene.light_drift = 0.1;
  options.scene.motion = true;
  options.scene.seed = 77;
  const model::Timeline timeline = Utterance();
  const auto times = FrameTimesMs(model::TimelineEndMs(timeline), media::FrameRate{25, 1});
  const auto curves = FrameCurvesFromModel(model::DefaultModel(), timeline, times);
  RenderVideo(curves, nullptr, options, dir.File("a.mp4"), dir.File("a.csv"));
  RenderVideo(curves, nullptr, options, dir.File("b.mp4"), dir.File("b.csv"));
  options.scene.seed = 78;
  RenderVideo(curves, nullptr, options, dir.File("c.mp4"), dir.File("c.csv"));
  EXPECT_EQ(io::ReadFile(dir.File("a.mp4")), io::ReadFile(dir.File("b.mp4")));
  EXPECT_EQ(io::ReadFile(dir.File("a.csv")), io::ReadFile(dir.File("b.csv")));
  EXPECT_NE(io::ReadFile(dir.File("a.mp4")), io::ReadFile(dir.File("c.mp4")));
  EXPECT_NE(io::ReadFile(dir.File("a.csv")), io::ReadFile(dir.File("c.csv")));  // the head moves differently
}

TEST(RenderVideo, CurveSamplesAreInterpolatedAtFrameTimes) {
  model::Curves c;
  c.times_ms = {20.0, 100.0};
  c.parameters = {"lower", "width", "opening", "upper", "extra"};
  c.values = {{0.2, 0.4}, {1.0, 0.8}, {0.0, 0.4}, {0.12, 0.2}, {5.0, 6.0}};
  const model::Curves f = FrameCurvesFromCurves(c, {0.0, 40.0, 80.0, 120.0});
  ASSERT_EQ(f.parameters, model::DefaultParameters());
  EXPECT_NEAR(f.values[0][0], 1.0, 1e-12);   // held before the first sample
  EXPECT_NEAR(f.values[1][1], 0.1, 1e-12);   // opening at 40 ms: a quarter of the way
  EXPECT_NEAR(f.values[3][2], 0.35, 1e-12);  // lower at 80 ms
  EXPECT_NEAR(f.values[2][3], 0.2, 1e-12);   // held after the last
  c.parameters[2] = "gap";
  EXPECT_THROW(FrameCurvesFromCurves(c, {0.0}), std::invalid_argument);
}

TEST(RenderVideo, BadCurvesLeaveNoFiles) {
  testing::TempDir dir;
  model::Curves c = FrameCurvesFromCurves(
      model::Curves{{0.0}, model::DefaultParameters(), {{1.0}, {0.1}, {0.12}, {0.14}}}, {0.0, 40.0, 80.0});
  c.values[1][2] = NAN;
  EXPECT_THROW(RenderVideo(c, nullptr, Small(), dir.File("x.mp4"), dir.File("x.csv")), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.mp4")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("x.csv")));
  c.times_ms[1] = 41.0;
  EXPECT_THROW(RenderVideo(c, nullptr, Small(), dir.File("x.mp4"), dir.File("x.csv")), std::invalid_argument);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 0);
}

}  // namespace
}  // namespace dvm::render
