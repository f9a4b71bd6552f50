#include "speech/espeak_synthesizer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/mandarin_finals.h"

namespace dvm::speech {
namespace {

size_t SampleAt(const SpokenUtterance& u, double ms) {
  return std::min(u.samples.size(), static_cast<size_t>(ms * u.sample_rate_hz / 1000.0));
}

double Rms(const SpokenUtterance& u, double from_ms, double to_ms) {
  const size_t a = SampleAt(u, from_ms), b = SampleAt(u, to_ms);
  double sum = 0.0;
  for (size_t i = a; i < b; ++i) sum += double(u.samples[i]) * u.samples[i];
  return b > a ? std::sqrt(sum / (b - a)) : 0.0;
}

// Zero crossings per ms, counting only swings beyond a small dead band.
double CrossingRate(const SpokenUtterance& u, double from_ms, double to_ms) {
  const size_t a = SampleAt(u, from_ms), b = SampleAt(u, to_ms);
  int crossings = 0, sign = 0;
  for (size_t i = a; i < b; ++i) {
    const int s = u.samples[i] > 0.002f ? 1 : u.samples[i] < -0.002f ? -1 : 0;
    if (s != 0 && sign != 0 && s != sign) ++crossings;
    if (s != 0) sign = s;
  }
  return crossings / (to_ms - from_ms);
}

TEST(EspeakSynthesizer, SyllablesSitInSilenceWithTheirPhonesInOrder) {
  SpeechOptions options;
  options.lead_ms = 300.0;
  options.pause_ms = 400.0;
  options.tail_ms = 200.0;
  const SpokenUtterance u = SpeakSyllables(model::ParsePinyinList("ba1 ma3"), options);
  EXPECT_EQ(u.sample_rate_hz, 22050);
  ASSERT_EQ(u.syllables.size(), 2u);
  const SpokenSyllable& ba = u.syllables[0];
  const SpokenSyllable& ma = u.syllables[1];
  EXPECT_GE(ba.start_ms, 300.0);
  EXPECT_LT(ba.start_ms, ba.initial_end_ms);
  EXPECT_LT(ba.initial_end_ms, ba.end_ms);
  EXPECT_GE(ma.start_ms - ba.end_ms, 400.0);
  EXPECT_GT(ba.end_ms - ba.start_ms, 100.0);
  EXPECT_EQ(ba.phonemes.front().name, "p");
  EXPECT_EQ(ma.phonemes.front().name, "m");
  // The audio is silent exactly where the lead, pause and tail are …
  EXPECT_EQ(Rms(u, 0.0, 300.0), 0.0);
  EXPECT_EQ(Rms(u, ba.end_ms + 20.0, ba.end_ms + 380.0), 0.0);
  EXPECT_EQ(Rms(u, u.duration_ms() - 200.0, u.duration_ms()), 0.0);
  // … and loud inside the finals the events mark.
  EXPECT_GT(Rms(u, ba.initial_end_ms, ba.end_ms), 0.05);
  EXPECT_GT(Rms(u, ma.initial_end_ms, ma.end_ms), 0.05);

  std::vector<std::string> phones;
  for (const auto& p : u.timeline.phones) phones.push_back(p.viseme);
  EXPECT_EQ(phones, (std::vector<std::string>{"sil", "b", "a", "sil", "m", "a", "sil"}));
  EXPECT_DOUBLE_EQ(u.timeline.phones[1].start_ms, ba.start_ms);
  EXPECT_DOUBLE_EQ(u.timeline.phones[2].start_ms, ba.initial_end_ms);
  EXPECT_DOUBLE_EQ(u.timeline.phones.back().end_ms, u.duration_ms());
  ASSERT_EQ(u.timeline.syllables.size(), 2u);
  EXPECT_EQ(u.timeline.syllables[1].pinyin, "ma3");
  model::ValidateTimeline(u.timeline);
}

TEST(EspeakSynthesizer, InitialFinalBoundaryIsWhereTheFricativeEnds) {
  // s, sh, x, c are noise: many zero crossings; the vowel after them is voiced: few.
  for (const char* pinyin : {"sa1", "sha1", "xi1", "ca1", "su4"}) {
    const SpokenUtterance u = SpeakSyllables(model::ParsePinyinList(pinyin), SpeechOptions{});
    const SpokenSyllable& s = u.syllables[0];
    const double initial = CrossingRate(u, s.start_ms, s.initial_end_ms);
    const double final = CrossingRate(u, s.initial_end_ms + 10.0, s.end_ms);
    EXPECT_GT(initial, 2.5 * final) << pinyin << ": " << initial << " vs " << final << " crossings/ms";
    EXPECT_GT(s.initial_end_ms - s.start_ms, 40.0) << pinyin;
  }
}

TEST(EspeakSynthesizer, EveryLegalSyllableSpeaksWithItsInitialApart) {
  for (const std::string& legal : model::mandarin::LegalSyllables()) {
    const model::PinyinSyllable syllable = model::ParsePinyin(legal + "1");
    const SpokenUtterance u = SpeakSyllables({syllable}, SpeechOptions{});
    ASSERT_EQ(u.syllables.size(), 1u) << legal;
    const SpokenSyllable& s = u.syllables[0];
    EXPECT_LT(s.start_ms, s.end_ms) << legal;
    if (!syllable.initial.empty()) {
      EXPECT_LT(s.start_ms, s.initial_end_ms) << legal;
    }
    EXPECT_GT(Rms(u, s.start_ms, s.end_ms), 0.01) << legal;
  }
}

TEST(EspeakSynthesizer, EspeakSpellingOfPinyin) {
  EXPECT_EQ(EspeakText(model::ParsePinyin("lü4")), "lv4");
  EXPECT_EQ(EspeakText(model::ParsePinyin("nu:e4")), "nve4");
  EXPECT_EQ(EspeakText(model::ParsePinyin("ma")), "ma5");
  EXPECT_EQ(EspeakText(model::ParsePinyin("zhuang1")), "zhuang1");
  EXPECT_EQ(EspeakText(model::ParsePinyin("yuan2")), "yuan2");
}

TEST(EspeakSynthesizer, BadRequestsAreRejected) {
  EXPECT_THROW(SpeakSyllables({}, SpeechOptions{}), std::invalid_argument);
  SpeechOptions slow;
  slow.rate_wpm = 10;
  EXPECT_THROW(SpeakSyllables(model::ParsePinyinList("ba1"), slow), std::invalid_argument);
  SpeechOptions voice;
  voice.voice = "no-such-voice";
  EXPECT_THROW(SpeakSyllables(model::ParsePinyinList("ba1"), voice), std::runtime_error);
  // The session recovers: the next call with the right voice works.
  EXPECT_EQ(SpeakSyllables(model::ParsePinyinList("ba1"), SpeechOptions{}).syllables.size(), 1u);
}

}  // namespace
}  // namespace dvm::speech
