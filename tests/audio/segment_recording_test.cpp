#include "audio/segment_recording.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "audio/syllable_corpus.h"
#include "io/labels.h"
#include "test_signals.h"

namespace dvm::audio {
namespace {

namespace fs = std::filesystem;

std::string ThreeSyllableWav() {
  AudioClip clip = testing::Silence(1500.0);
  testing::AddFrication(clip, 200, 300, 0.01, 1);  // "s" of sa1
  testing::AddVowel(clip, 300, 500, 0.3);
  testing::AddVowel(clip, 700, 900, 0.3);          // a1
  testing::AddVowel(clip, 1100, 1300, 0.3);        // ba1
  const std::string path = testing::TempPath("three.wav");
  WriteWav(path, clip);
  return path;
}

TEST(SegmentRecording, TranscriptGivesPinyinSyllablesAndVisemePhones) {
  SegmentOptions options;
  options.transcript = "sa1 a1 ba1";
  const RecordingSegmentation r = SegmentRecording(ThreeSyllableWav(), options);
  const model::Timeline& t = r.timeline;
  ASSERT_EQ(t.syllables.size(), 3u);
  EXPECT_EQ(t.syllables[0].pinyin, "sa1");
  EXPECT_EQ(t.syllables[2].pinyin, "ba1");
  std::vector<std::string> labels;
  for (const auto& p : t.phones) labels.push_back(p.viseme);
  EXPECT_EQ(labels, (std::vector<std::string>{"sil", "s", "a", "sil", "a", "sil", "b", "a", "sil"}));
  EXPECT_DOUBLE_EQ(t.phones.front().start_ms, 0.0);
  EXPECT_NEAR(t.phones.back().end_ms, 1500.0, 0.1);
  model::ValidateTimeline(t);

  const std::string grid = testing::TempPath("three.TextGrid");
  io::WriteLabels(grid, t);
  const model::Timeline back = io::ReadLabels(grid);
  ASSERT_EQ(back.syllables.size(), 3u);
  EXPECT_EQ(back.phones.size(), t.phones.size());
  EXPECT_NEAR(back.phones[1].end_ms, t.phones[1].end_ms, 1e-6);
}

TEST(SegmentRecording, WithoutTranscriptLabelsStayReadable) {
  const std::string wav = ThreeSyllableWav();
  SegmentOptions options;
  const RecordingSegmentation grid_result = SegmentRecording(wav, options);
  ASSERT_EQ(grid_result.timeline.syllables.size(), 3u);
  EXPECT_EQ(grid_result.timeline.syllables[1].pinyin, "syl");
  bool saw_initial = false, saw_final = false;
  for (const auto& p : grid_result.timeline.phones) {
    saw_initial = saw_initial || p.viseme == kInitialLabel;
    saw_final = saw_final || p.viseme == kFinalLabel;
  }
  EXPECT_TRUE(saw_initial);
  EXPECT_TRUE(saw_final);
  const std::string grid = testing::TempPath("untranscribed.TextGrid");
  io::WriteLabels(grid, grid_result.timeline);
  EXPECT_EQ(io::ReadLabels(grid).syllables.size(), 3u);

  options.unknown_phones = UnknownPhones::kOmit;
  const RecordingSegmentation txt_result = SegmentRecording(wav, options);
  const std::string txt = testing::TempPath("untranscribed.txt");
  io::WriteLabels(txt, txt_result.timeline);
  const model::Timeline back = io::ReadLabels(txt);
  EXPECT_EQ(back.syllables.size(), 3u);
  for (const auto& p : back.phones) EXPECT_EQ(p.viseme, "sil");
  EXPECT_EQ(back.phones.size(), 4u);
}

TEST(SegmentRecording, BadTranscriptNamesTheSyllable) {
  SegmentOptions options;
  options.transcript = "ba1 xyz3";
  try {
    SegmentRecording(ThreeSyllableWav(), options);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("three.wav"), std::string::npos) << e.what();
  }
}

TEST(SegmentRecording, FeatureCsvMarksTheSyllables) {
  const RecordingSegmentation r = SegmentRecording(ThreeSyllableWav(), {});
  const std::string path = testing::TempPath("features.csv");
  WriteFeatureCsv(path, r.segmentation);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_ms,log_energy,zcr,syllable");
  size_t rows = 0, inside = 0;
  while (std::getline(in, line)) {
    ++rows;
    inside += line.back() == '1';
  }
  EXPECT_EQ(rows, r.segmentation.features.track.size());
  EXPECT_NEAR(static_cast<double>(inside), 70.0, 4.0);  // 700 ms of 10 ms frames
}

TEST(SegmentRecording, WaveformEnvelopeHoldsTheExtremes) {
  AudioClip clip = testing::Silence(100.0);
  clip.samples[10] = 0.5f;
  clip.samples[1500] = -0.25f;
  const WaveformEnvelope e = MakeWaveformEnvelope(clip, 4);
  ASSERT_EQ(e.max.size(), 4u);
  EXPECT_FLOAT_EQ(e.max[0], 0.5f);
  EXPECT_FLOAT_EQ(e.min[3], -0.25f);
  EXPECT_DOUBLE_EQ(e.column_ms, 25.0);
  EXPECT_THROW(MakeWaveformEnvelope(clip, 0), std::invalid_argument);
}

// Real continuous Mandarin: exactly the transcript's count, each syllable holding a peak
// of the energy track that stands above the noise.
void ExpectSyllablesOnPeaks(const std::string& name, const std::string& transcript, size_t count) {
  const std::string path = std::string(DVM_SHARED_MEDIA) + "/mandarin/" + name;
  if (!fs::exists(path)) GTEST_SKIP() << path << " missing";
  SegmentOptions options;
  options.transcript = transcript;
  const RecordingSegmentation r = SegmentRecording(path, options);
  ASSERT_EQ(r.segmentation.syllables.size(), count);
  const FeatureTrack& track = r.segmentation.features.track;
  for (const SyllableCut& cut : r.segmentation.syllables) {
    bool peak = false;
    for (size_t k = 1; k + 1 < track.size(); ++k) {
      const double t = track.FrameTimeMs(k);
      if (t <= cut.start_ms || t >= cut.end_ms) continue;
      const auto& e = track.log_energy_db;
      peak = peak || (e[k] >= e[k - 1] && e[k] >= e[k + 1] && e[k] > r.segmentation.upper_threshold_db);
    }
    EXPECT_TRUE(peak) << name << ": no energy peak in " << cut.start_ms << "-" << cut.end_ms;
    EXPECT_GE(cut.end_ms - cut.start_ms, 40.0);
  }
  EXPECT_EQ(r.timeline.syllables.size(), count);
  model::ValidateTimeline(r.timeline);
}

TEST(SegmentRecording, AishellSentenceHasItsTwelveSyllables) {
  ExpectSyllablesOnPeaks("aishell-BAC009S0724W0121.wav",
                         "guang3 zhou1 shi4 fang2 di4 chan3 zhong1 jie4 xie2 hui4 fen1 xi1", 12);
}

TEST(SegmentRecording, PaddleSpeechSentenceHasItsTwentySyllables) {
  ExpectSyllablesOnPeaks("paddlespeech_zh.wav",
                         "wo3 ren4 wei2 pao3 bu4 zui4 zhong4 yao4 de5 jiu4 shi4 gei3 wo3 dai4 "
                         "lai2 le5 shen1 ti3 jian4 kang1",
                         20);
}

TEST(SegmentCommand, ExitCodesFollowTheContract) {
  const std::string program = std::string(DVM_BIN_DIR) + "/dvm-segment";
  if (!fs::exists(program)) GTEST_SKIP() << "dvm-segment not built";
  const std::string out = testing::TempPath("command.TextGrid");
  const std::string wav = ThreeSyllableWav();
  auto run = [](const std::string& args) {
    const int status = std::system((args + " > /dev/null 2>&1").c_str());
    return WEXITSTATUS(status);
  };
  EXPECT_EQ(run(program + " '" + wav + "' -o '" + out + "' --transcript 'sa1 a1 ba1'"), 0);
  EXPECT_EQ(io::ReadLabels(out).syllables.size(), 3u);
  EXPECT_EQ(run(program + " '" + wav + "'"), 2);  // no -o
  EXPECT_EQ(run(program + " '" + wav + "' -o '" + out + "' --hop-ms 100"), 2);
  EXPECT_EQ(run(program + " '" + wav + "' -o '" + testing::TempPath("labels.json") + "'"), 2);
  EXPECT_EQ(run(program + " missing.wav -o '" + out + "'"), 1);
}

}  // namespace
}  // namespace dvm::audio
