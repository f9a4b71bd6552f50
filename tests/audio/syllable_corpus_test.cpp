#include "audio/syllable_corpus.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "audio/energy_segmenter.h"
#include "test_signals.h"

namespace dvm::audio {
namespace {

double Power(const std::vector<float>& x) {
  double s = 0.0;
  for (float v : x) s += double(v) * v;
  return s / static_cast<double>(x.size());
}

TEST(SyllableCorpus, SoundExtentFollowsThe35DbRule) {
  AudioClip clip = testing::Silence(400.0);
  testing::AddVowel(clip, 100.0, 300.0, 0.3);
  const SoundExtent e = MeasureSoundExtent(clip);
  EXPECT_NEAR(e.onset_ms, 97.0, 3.0);  // window centres that already see the ramp
  EXPECT_NEAR(e.offset_ms, 303.0, 3.0);
  // A clip cut tight to its sound is measured as if set in silence.
  AudioClip tight;
  tight.sample_rate_hz = clip.sample_rate_hz;
  tight.samples.assign(clip.samples.begin() + 1600, clip.samples.begin() + 4800);
  const SoundExtent t = MeasureSoundExtent(tight);
  EXPECT_NEAR(t.onset_ms, e.onset_ms - 100.0, 0.5);
  EXPECT_NEAR(t.offset_ms, e.offset_ms - 100.0, 0.5);
  EXPECT_THROW(MeasureSoundExtent(testing::Silence(100.0)), std::invalid_argument);
}

TEST(SyllableCorpus, MixedUtteranceKeepsThePausesAsked) {
  AudioClip a = testing::Silence(300.0), b = testing::Silence(250.0);
  testing::AddVowel(a, 50.0, 250.0, 0.3);
  testing::AddVowel(b, 20.0, 230.0, 0.2);
  const MixedUtterance u = MixUtterance({&a, &b, &a}, {120.0, 400.0}, {"x", "y", "z"}, {});
  ASSERT_EQ(u.truth.size(), 3u);
  EXPECT_NEAR(u.truth[0].start_ms, 300.0, 0.1);
  EXPECT_NEAR(u.truth[1].start_ms - u.truth[0].end_ms, 120.0, 0.1);
  EXPECT_NEAR(u.truth[2].start_ms - u.truth[1].end_ms, 400.0, 0.1);
  EXPECT_NEAR(u.clip.DurationMs() - u.truth[2].end_ms, 300.0, 1.0);
  EXPECT_EQ(u.truth[1].pinyin, "y");
  EXPECT_GT(u.speech_power, 0.0);
}

TEST(SyllableCorpus, NoiseIsAddedAtTheAskedSnr) {
  AudioClip a = testing::Silence(500.0);
  testing::AddVowel(a, 50.0, 450.0, 0.3);
  const MixedUtterance clean = MixUtterance({&a, &a}, {200.0}, {}, {});
  const std::vector<double> shaping = SpeechShapingFilter({&a}, 12);
  for (NoiseKind kind : {NoiseKind::kWhite, NoiseKind::kSpeechShaped}) {
    MixedUtterance noisy = clean;
    std::mt19937 rng(4);
    AddNoise(noisy, 20.0, kind, shaping, rng);
    std::vector<float> noise(noisy.clip.samples.size());
    for (size_t i = 0; i < noise.size(); ++i) noise[i] = noisy.clip.samples[i] - clean.clip.samples[i];
    EXPECT_NEAR(10.0 * std::log10(clean.speech_power / Power(noise)), 20.0, 0.05);
  }
}

TEST(SyllableCorpus, SpeechShapingFilterRecoversAnAllPoleProcess) {
  AudioClip ar;
  ar.sample_rate_hz = 16000.0;
  std::mt19937 rng(8);
  std::normal_distribution<double> gauss(0.0, 0.01);
  double y = 0.0;
  for (int i = 0; i < 64000; ++i) ar.samples.push_back(static_cast<float>(y = 0.9 * y + gauss(rng)));
  const std::vector<double> a = SpeechShapingFilter({&ar}, 2);
  EXPECT_NEAR(a[1], -0.9, 0.02);
  EXPECT_NEAR(a[2], 0.0, 0.02);
}

// A small seeded version of bench/audio_segment_bench.cpp on real syllables.
TEST(SyllableCorpus, GcinVoiceMiniCorpusAtSnr20) {
  const auto pool = FindIsolatedSyllables("/usr/share/gcin-voice/ogg");
  if (pool.size() < 100) GTEST_SKIP() << "gcin-voice is not installed";
  std::map<std::string, AudioClip> cache;
  auto clip_of = [&](const IsolatedSyllable& item) -> const AudioClip* {
    auto it = cache.find(item.path);
    if (it == cache.end()) it = cache.emplace(item.path, ReadAudio(item.path)).first;
    return &it->second;
  };
  std::vector<const AudioClip*> sample;
  for (size_t i = 0; i < pool.size(); i += 60) sample.push_back(clip_of(pool[i]));
  const std::vector<double> shaping = SpeechShapingFilter(sample, 16);

  std::mt19937 rng(2024);
  const EnergySegmenter segmenter;
  size_t utterances = 0, right = 0;
  std::vector<double> errors;
  for (int u = 0; u < 16; ++u) {
    const std::string speaker = u % 2 == 0 ? "3" : "5";
    std::vector<const AudioClip*> clips;
    std::vector<double> pauses;
    const size_t n = std::uniform_int_distribution<size_t>(3, 8)(rng);
    while (clips.size() < n) {
      const IsolatedSyllable& item = pool[std::uniform_int_distribution<size_t>(0, pool.size() - 1)(rng)];
      if (item.speaker != speaker) continue;
      // Three gcin-voice files are near silence (−50 dB, the rest about −15 dB).
      if (MeasureSoundExtent(*clip_of(item)).peak_db < -40.0) continue;
      clips.push_back(clip_of(item));
      if (clips.size() > 1) pauses.push_back(std::uniform_real_distribution<double>(80.0, 600.0)(rng));
    }
    const MixedUtterance clean = MixUtterance(clips, pauses, {}, {});
    for (NoiseKind kind : {NoiseKind::kWhite, NoiseKind::kSpeechShaped}) {
      MixedUtterance noisy = clean;
      AddNoise(noisy, 20.0, kind, shaping, rng);
      const Segmentation s = segmenter.Segment(noisy.clip);
      ++utterances;
      if (s.syllables.size() != noisy.truth.size()) continue;
      ++right;
      for (size_t i = 0; i < s.syllables.size(); ++i) {
        errors.push_back(std::fabs(s.syllables[i].start_ms - noisy.truth[i].start_ms));
        errors.push_back(std::fabs(s.syllables[i].end_ms - noisy.truth[i].end_ms));
      }
    }
  }
  EXPECT_GE(right, utterances - 1) << right << " of " << utterances << " utterances counted right";
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  EXPECT_LE(errors[errors.size() / 2], 5.0);
  EXPECT_LE(errors[errors.size() * 95 / 100], 30.0);
}

}  // namespace
}  // namespace dvm::audio
