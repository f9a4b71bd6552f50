#include "audio/syllable_splitter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "audio/features.h"
#include "test_signals.h"

namespace dvm::audio {
namespace {

struct Split {
  Features features;
  SplitContours contours;
  std::vector<TickSpan> syllables;
  double CutMs(size_t i) const { return features.fine.FrameTimeMs(syllables[i].on); }
};

// Splits the clip's one run of speech [start_ms, end_ms] into `count` syllables.
Split SplitRun(const AudioClip& clip, double start_ms, double end_ms, size_t count,
               const SplitterOptions& options = {}) {
  Split s;
  s.features = ComputeFeatures(clip);
  s.contours = ComputeSplitContours(clip, s.features.fine, options);
  const TickSpan run{s.features.fine.NearestFrame(start_ms), s.features.fine.NearestFrame(end_ms)};
  s.syllables = SplitSpans(s.contours, {run}, count, options);
  return s;
}

// A vowel whose amplitude follows `gain(t_ms)` from start to end (harmonics of 150 Hz).
template <typename Gain>
void AddShapedVowel(AudioClip& clip, double start_ms, double end_ms, Gain gain) {
  for (size_t i = testing::Index(clip, start_ms); i < testing::Index(clip, end_ms); ++i) {
    const double t = static_cast<double>(i) / clip.sample_rate_hz;
    double v = 0.0;
    for (int h = 1; h <= 5; ++h) v += std::sin(2 * M_PI * 150.0 * h * t) / h;
    clip.samples[i] += static_cast<float>(gain(1000.0 * t) * v / 1.5);
  }
}

TEST(SyllableSplitter, CutsAtTheEnergyValleysNotAtEqualShares) {
  // Three vowels run together, 9 dB dips at 330 and 620 ms: shares of 160 / 290 / 180 ms.
  AudioClip clip = testing::Silence(1100.0);
  AddShapedVowel(clip, 170, 800, [](double t) {
    const double dip = std::min(std::fabs(t - 330.0), std::fabs(t - 620.0));
    return 0.25 * (dip < 25.0 ? 0.35 + 0.65 * dip / 25.0 : 1.0);
  });
  const Split s = SplitRun(clip, 170, 800, 3);
  ASSERT_EQ(s.syllables.size(), 3u);
  EXPECT_NEAR(s.CutMs(1), 330.0, 10.0);
  EXPECT_NEAR(s.CutMs(2), 620.0, 10.0);
  for (const TickSpan& syllable : s.syllables) EXPECT_GE(PeakProminenceDb(s.contours, syllable), 3.0);
  // The programme's optimum: no other split scores higher, e.g. equal shares, or the
  // chosen cuts moved by 20 ms.
  const TickSpan run{s.syllables.front().on, s.syllables.back().off};
  const double best = SplitScore(s.contours, {run}, s.syllables, {});
  const size_t third = (run.off + 1 - run.on) / 3;
  const std::vector<TickSpan> equal = {
      {run.on, run.on + third - 1}, {run.on + third, run.on + 2 * third - 1}, {run.on + 2 * third, run.off}};
  EXPECT_GT(best, SplitScore(s.contours, {run}, equal, {}));
  std::vector<TickSpan> moved = s.syllables;
  moved[0].off += 20;
  moved[1].on += 20;
  EXPECT_GT(best, SplitScore(s.contours, {run}, moved, {}));
}

TEST(SyllableSplitter, AFricativeStartsTheSyllableAfterIt) {
  // "a sa": vowel, a fricative as loud as the vowel's tail, vowel. The energy is lowest
  // where the fricative meets the second vowel; the cut belongs where the fricative starts.
  AudioClip clip = testing::Silence(1000.0);
  testing::AddVowel(clip, 200, 420, 0.25);
  testing::AddFrication(clip, 420, 540, 0.03, 7);
  testing::AddVowel(clip, 540, 760, 0.25);
  const Split s = SplitRun(clip, 200, 760, 2);
  ASSERT_EQ(s.syllables.size(), 2u);
  EXPECT_NEAR(s.CutMs(1), 420.0, 15.0);  // the ±15 ms band averages spread an abrupt onset
}

TEST(SyllableSplitter, AFadingTailIsNoSyllable) {
  // Two vowels with a dip at 400 ms, the second fading out slowly (a creaky tail with a
  // ripple on it): two syllables cut at the dip, not one plus the tail.
  AudioClip clip = testing::Silence(1200.0);
  AddShapedVowel(clip, 200, 950, [](double t) {
    const double dip = std::fabs(t - 400.0);
    if (t < 600.0) return 0.25 * (dip < 25.0 ? 0.35 + 0.65 * dip / 25.0 : 1.0);
    return 0.25 * std::exp(-(t - 600.0) / 60.0) * (1.0 + 0.15 * std::sin(2 * M_PI * (t - 600.0) / 80.0));
  });
  const Split s = SplitRun(clip, 200, 950, 2);
  ASSERT_EQ(s.syllables.size(), 2u);
  EXPECT_NEAR(s.CutMs(1), 400.0, 10.0);
}

TEST(SyllableSplitter, WithoutEvidenceTheDurationPriorSharesTheRun) {
  AudioClip clip = testing::Silence(1000.0);
  testing::AddVowel(clip, 200, 800, 0.25);  // steady: no valley, no spectral change
  const Split s = SplitRun(clip, 200, 800, 2);
  ASSERT_EQ(s.syllables.size(), 2u);
  EXPECT_NEAR(s.CutMs(1), 500.0, 60.0);
  EXPECT_LT(PeakProminenceDb(s.contours, s.syllables[0]), 1.0);  // no peak of its own
}

TEST(SyllableSplitter, ImpossibleCountsGiveNothing) {
  AudioClip clip = testing::Silence(1000.0);
  testing::AddVowel(clip, 200, 400, 0.25);
  const Split s = SplitRun(clip, 200, 400, 4);  // 4 × 60 ms > 200 ms
  EXPECT_TRUE(s.syllables.empty());
  const TickSpan run = {200, 400};
  EXPECT_TRUE(SplitSpans(s.contours, {run, {500, 700}}, 1, {}).empty());
  EXPECT_EQ(SplitSpans(s.contours, {run}, 1, {}).size(), 1u);
}

TEST(SyllableSplitter, InvalidOptionsAreRejectedWithAReason) {
  SplitterOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.duration_sigma = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("duration sigma"), std::string::npos) << why;
  o = {};
  o.frication_onset_fraction = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace dvm::audio
