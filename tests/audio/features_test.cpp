#include "audio/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "test_signals.h"

namespace dvm::audio {
namespace {

AudioClip Sine(double frequency_hz, double amplitude, double duration_ms, double rate_hz = 16000.0) {
  AudioClip clip = testing::Silence(duration_ms, rate_hz);
  for (size_t i = 0; i < clip.samples.size(); ++i) {
    clip.samples[i] = static_cast<float>(amplitude * std::sin(2 * M_PI * frequency_hz * i / rate_hz));
  }
  return clip;
}

double Mean(const std::vector<double>& v, size_t from, size_t to) {
  double s = 0.0;
  for (size_t k = from; k < to; ++k) s += v[k];
  return s / static_cast<double>(to - from);
}

TEST(Features, EnergyOfASineIsItsMeanSquare) {
  const Features f = ComputeFeatures(Sine(440.0, 0.5, 1000.0));
  const double expected_db = 10.0 * std::log10(0.5 * 0.5 / 2.0);
  ASSERT_GT(f.track.size(), 90u);
  for (size_t k = 0; k < f.track.size(); ++k) EXPECT_NEAR(f.track.log_energy_db[k], expected_db, 0.15);
}

TEST(Features, ZeroCrossingRateOfASineIsTwiceItsFrequency) {
  for (double rate : {16000.0, 44100.0}) {
    const Features f = ComputeFeatures(Sine(1000.0, 0.3, 1000.0, rate));
    EXPECT_NEAR(Mean(f.track.zcr_per_s, 5, f.track.size()), 2000.0, 60.0) << rate;
  }
}

TEST(Features, DcOffsetChangesNeitherEnergyNorCrossings) {
  AudioClip plain = Sine(700.0, 0.2, 800.0);
  AudioClip shifted = plain;
  testing::Scale(shifted, 1.0, 0.3);
  const Features a = ComputeFeatures(plain), b = ComputeFeatures(shifted);
  ASSERT_EQ(a.track.size(), b.track.size());
  for (size_t k = 2; k < a.track.size(); ++k) {
    EXPECT_NEAR(a.track.log_energy_db[k], b.track.log_energy_db[k], 0.05);
    EXPECT_NEAR(a.track.zcr_per_s[k], b.track.zcr_per_s[k], 41.0);
  }
}

TEST(Features, DeadBandIgnoresNoiseNearZero) {
  // Quiet noise everywhere, a loud high-pitched burst in the middle: the noise crosses zero
  // all the time but never leaves the dead band, the burst does.
  AudioClip clip = testing::Silence(1000.0);
  testing::AddWhiteNoise(clip, 0.001, 3);
  for (size_t i = testing::Index(clip, 400); i < testing::Index(clip, 600); ++i) {
    clip.samples[i] += static_cast<float>(0.3 * std::sin(2 * M_PI * 3000.0 * i / 16000.0));
  }
  const Features f = ComputeFeatures(clip);
  EXPECT_GT(f.dead_band, 0.002);
  EXPECT_LT(Mean(f.track.zcr_per_s, 0, 30), 100.0);     // 0..300 ms: noise only
  EXPECT_NEAR(Mean(f.track.zcr_per_s, 42, 56), 6000.0, 150.0);
  FeatureOptions no_band;
  no_band.dead_band_noise_factor = 0.0;
  no_band.min_dead_band = 0.0;
  EXPECT_GT(Mean(ComputeFeatures(clip, no_band).track.zcr_per_s, 0, 30), 3000.0);
}

TEST(Features, FramesAreCentredOnTheStreamClock) {
  AudioClip clip = Sine(200.0, 0.1, 500.0);
  clip.start_ms = 1000.0;
  const Features f = ComputeFeatures(clip);
  EXPECT_DOUBLE_EQ(f.track.window_ms, 25.0);
  EXPECT_DOUBLE_EQ(f.track.hop_ms, 10.0);
  EXPECT_DOUBLE_EQ(f.track.FrameTimeMs(0), 1012.5);
  EXPECT_EQ(f.track.size(), 48u);  // 1 + (500 - 25) / 10
  EXPECT_EQ(f.track.NearestFrame(1100.0), 9u);
  EXPECT_DOUBLE_EQ(f.fine.FrameTimeMs(0), 1005.0);
  EXPECT_DOUBLE_EQ(f.fine.hop_ms, 1.0);
}

TEST(Features, OptionsSayWhatIsWrong) {
  FeatureOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.hop_ms = 40.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("hop_ms"), std::string::npos);
  EXPECT_THROW(ComputeFeatures(Sine(100, 0.1, 100), o), std::invalid_argument);
  EXPECT_THROW(ComputeFeatures(testing::Silence(10.0)), std::invalid_argument);
}

TEST(Features, CsvHasTheDocumentedHeaderAndOneRowPerFrame) {
  const Features f = ComputeFeatures(Sine(300.0, 0.1, 300.0));
  const std::string csv = FormatFeatureCsv(f.track);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_ms,log_energy,zcr");
  size_t rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, f.track.size());
  std::vector<bool> flags(f.track.size(), true);
  EXPECT_EQ(FormatFeatureCsv(f.track, &flags).substr(0, 32), "time_ms,log_energy,zcr,syllable\n");
}

}  // namespace
}  // namespace dvm::audio
