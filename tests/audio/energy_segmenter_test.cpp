#include "audio/energy_segmenter.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_signals.h"

namespace dvm::audio {
namespace {

struct Burst {
  double start_ms, end_ms;
};

const std::vector<Burst> kBursts = {{200, 420}, {600, 780}, {1050, 1400}, {1700, 1850}};

AudioClip Bursts(const std::vector<Burst>& bursts, double amplitude = 0.3) {
  AudioClip clip = testing::Silence(2100.0);
  for (const Burst& b : bursts) testing::AddVowel(clip, b.start_ms, b.end_ms, amplitude);
  return clip;
}

void ExpectCuts(const Segmentation& s, const std::vector<Burst>& bursts, double tolerance_ms) {
  ASSERT_EQ(s.syllables.size(), bursts.size());
  for (size_t i = 0; i < bursts.size(); ++i) {
    EXPECT_NEAR(s.syllables[i].start_ms, bursts[i].start_ms, tolerance_ms) << "syllable " << i;
    EXPECT_NEAR(s.syllables[i].end_ms, bursts[i].end_ms, tolerance_ms) << "syllable " << i;
  }
}

TEST(EnergySegmenter, SilenceAndSteadyNoiseYieldNoSyllables) {
  EXPECT_TRUE(EnergySegmenter().Segment(testing::Silence(1000.0)).syllables.empty());
  AudioClip noise = testing::Silence(2000.0);
  testing::AddWhiteNoise(noise, 0.01, 11);
  EXPECT_TRUE(EnergySegmenter().Segment(noise).syllables.empty());
}

TEST(EnergySegmenter, ToneBurstsAreFoundAtTheirOnsetsAndOffsets) {
  // Raised-cosine ramps of 5 ms: the sound is within 35 dB of its peak from about 0.3 ms
  // into the ramp, and 10 ms windows centred up to 5 ms before it already see it.
  ExpectCuts(EnergySegmenter().Segment(Bursts(kBursts)), kBursts, 6.0);
}

TEST(EnergySegmenter, DcOffsetLevelAndSteadyNoiseChangeLittle) {
  const Segmentation reference = EnergySegmenter().Segment(Bursts(kBursts));
  for (double gain_db : {-20.0, 0.0, 20.0}) {
    AudioClip clip = Bursts(kBursts, 0.08);
    testing::Scale(clip, std::pow(10.0, gain_db / 20.0), 0.25);  // and a DC offset
    const Segmentation s = EnergySegmenter().Segment(clip);
    ExpectCuts(s, kBursts, 6.0);
    for (size_t i = 0; i < s.syllables.size() && i < reference.syllables.size(); ++i) {
      EXPECT_NEAR(s.syllables[i].start_ms, reference.syllables[i].start_ms, 1.5) << gain_db;
      EXPECT_NEAR(s.syllables[i].end_ms, reference.syllables[i].end_ms, 1.5) << gain_db;
    }
  }
  AudioClip noisy = Bursts(kBursts, 0.3);
  testing::AddWhiteNoise(noisy, 0.3 / std::sqrt(2.0) / 10.0, 5);  // 20 dB below the bursts
  ExpectCuts(EnergySegmenter().Segment(noisy), kBursts, 15.0);  // the bench p95 at 20 dB is ~15 ms
}

TEST(EnergySegmenter, ShortPausesJoinAndShortSoundsAreDropped) {
  AudioClip clip = testing::Silence(1500.0);
  testing::AddVowel(clip, 200, 400, 0.3);
  testing::AddVowel(clip, 420, 600, 0.3);   // 20 ms after: the same syllable
  testing::AddVowel(clip, 1000, 1025, 0.3); // a 25 ms click
  const Segmentation s = EnergySegmenter().Segment(clip);
  ASSERT_EQ(s.syllables.size(), 1u);
  EXPECT_NEAR(s.syllables[0].start_ms, 200.0, 6.0);
  EXPECT_NEAR(s.syllables[0].end_ms, 600.0, 6.0);
}

// A weak fricative (30 dB below the vowel) before a vowel, both inside one syllable.
AudioClip FricativeSyllable(double noise_rms = 0.0) {
  AudioClip clip = testing::Silence(1200.0);
  testing::AddFrication(clip, 300, 420, 0.3 / std::sqrt(2.0) * std::pow(10.0, -30.0 / 20.0), 9);
  testing::AddVowel(clip, 420, 700, 0.3);
  if (noise_rms > 0.0) testing::AddWhiteNoise(clip, noise_rms, 21);
  return clip;
}

TEST(EnergySegmenter, UnvoicedInitialIsKeptAndSplitFromTheFinal) {
  const Segmentation s = EnergySegmenter().Segment(FricativeSyllable());
  ASSERT_EQ(s.syllables.size(), 1u);
  EXPECT_NEAR(s.syllables[0].start_ms, 300.0, 8.0);
  EXPECT_TRUE(s.syllables[0].has_initial());
  EXPECT_NEAR(s.syllables[0].final_start_ms, 420.0, 10.0);
  EXPECT_NEAR(s.syllables[0].end_ms, 700.0, 6.0);
}

TEST(EnergySegmenter, ZeroCrossingsExtendOverAFricativeTheEnergyMisses) {
  // A fricative 42 dB below the vowel: outside the 35 dB the energy boundary allows, but
  // its crossings leave the dead band.
  AudioClip clip = testing::Silence(1200.0);
  testing::AddFrication(clip, 300, 420, 0.3 / std::sqrt(2.0) * std::pow(10.0, -42.0 / 20.0), 9);
  testing::AddVowel(clip, 420, 700, 0.3);
  const Segmentation with = EnergySegmenter().Segment(clip);
  ASSERT_EQ(with.syllables.size(), 1u);
  EXPECT_NEAR(with.syllables[0].start_ms, 300.0, 10.0);
  SegmenterOptions no_extension;
  no_extension.zcr_lookback_ms = 0.0;
  const Segmentation without = EnergySegmenter(no_extension).Segment(clip);
  ASSERT_EQ(without.syllables.size(), 1u);
  EXPECT_NEAR(without.syllables[0].start_ms, 420.0, 10.0);
}

TEST(EnergySegmenter, TranscriptMergesTheNearestCandidates) {
  const std::vector<Burst> bursts = {{200, 400}, {480, 650}, {1100, 1300}};  // 80 ms, 450 ms apart
  const auto pinyin = model::ParsePinyinList("ba1 ma1");
  const Segmentation s = EnergySegmenter().Segment(Bursts(bursts), pinyin);
  ASSERT_EQ(s.syllables.size(), 2u);
  EXPECT_EQ(s.candidates, 3u);
  EXPECT_EQ(s.merges, 1);
  EXPECT_NEAR(s.syllables[0].start_ms, 200.0, 6.0);
  EXPECT_NEAR(s.syllables[0].end_ms, 650.0, 6.0);
  EXPECT_NEAR(s.syllables[1].start_ms, 1100.0, 6.0);
}

TEST(EnergySegmenter, TranscriptSplitsAtTheDeepestValley) {
  // Two vowels run together with an 8 dB dip between them at 500 ms.
  AudioClip clip = testing::Silence(1200.0);
  testing::AddVowel(clip, 200, 800, 0.12);
  testing::AddVowel(clip, 200, 490, 0.2, 150.0);
  testing::AddVowel(clip, 510, 800, 0.2, 150.0);
  const Segmentation s = EnergySegmenter().Segment(clip, model::ParsePinyinList("ma1 ma1"));
  ASSERT_EQ(s.syllables.size(), 2u);
  EXPECT_EQ(s.candidates, 1u);
  EXPECT_EQ(s.splits, 1);
  EXPECT_NEAR(s.syllables[0].end_ms, 500.0, 12.0);
  EXPECT_DOUBLE_EQ(s.syllables[0].end_ms, s.syllables[1].start_ms);
}

TEST(EnergySegmenter, TooFewEnergyPeaksForTheTranscriptIsAnError) {
  AudioClip clip = Bursts(kBursts);
  clip.source_name = "four_bursts.wav";
  try {
    EnergySegmenter().Segment(clip, model::ParsePinyinList("a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1 a1"));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("four_bursts.wav"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("14 syllables"), std::string::npos) << e.what();
  }
  EXPECT_THROW(EnergySegmenter().Segment(testing::Silence(500.0), model::ParsePinyinList("a1")),
               std::invalid_argument);
}

TEST(EnergySegmenter, ZeroInitialSyllablesGetNoInitial) {
  const AudioClip clip = FricativeSyllable();
  const Segmentation with_initial = EnergySegmenter().Segment(clip, model::ParsePinyinList("sa1"));
  ASSERT_EQ(with_initial.syllables.size(), 1u);
  EXPECT_TRUE(with_initial.syllables[0].has_initial());
  const Segmentation zero = EnergySegmenter().Segment(clip, model::ParsePinyinList("a1"));
  ASSERT_EQ(zero.syllables.size(), 1u);
  EXPECT_FALSE(zero.syllables[0].has_initial());
  EXPECT_EQ(zero.syllables[0].final_start_ms, zero.syllables[0].start_ms);
}

TEST(EnergySegmenter, InvalidOptionsAreRejectedWithAReason) {
  SegmenterOptions o;
  o.lower_threshold_db = 12.0;  // above the upper one
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_FALSE(why.empty());
  EXPECT_THROW(EnergySegmenter{o}, std::invalid_argument);
}

}  // namespace
}  // namespace dvm::audio
