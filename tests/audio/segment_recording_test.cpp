#include "audio/segment_recording.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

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

// Real continuous Mandarin against a hand-made reference alignment
// (tests/audio/data/<name>.tsv: pinyin, start_ms, end_ms, nucleus_ms, own_peak).
struct ReferenceSyllable {
  std::string pinyin;
  double start_ms = 0.0, end_ms = 0.0, nucleus_ms = 0.0;
  bool own_peak = true;  // false: the energy has no peak of its own there (see the file)
};

std::vector<ReferenceSyllable> ReadReference(const std::string& name) {
  const std::string path = std::string(DVM_SOURCE_DIR) + "/tests/audio/data/" + name + ".tsv";
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<ReferenceSyllable> syllables;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    ReferenceSyllable s;
    std::string own;
    fields >> s.pinyin >> s.start_ms >> s.end_ms >> s.nucleus_ms >> own;
    EXPECT_TRUE(fields || fields.eof()) << path << ": bad line '" << line << "'";
    s.own_peak = own != "no";
    syllables.push_back(s);
  }
  return syllables;
}

// The syllable's most prominent energy peak, on the 1 ms track's power averaged over
// ±5 ms (a 20 ms window: fine enough to see the 20-30 ms dip between a fricative and its
// vowel, which the 25 ms track fills in, smooth enough not to see pitch periods): how far
// a local maximum stands above the lowest point on each side of it within the syllable,
// the smaller of the two drops. 0 when the energy only rises or only falls.
double ProminenceDb(const FeatureTrack& fine, const SyllableCut& cut) {
  std::vector<double> e;
  for (size_t j = 0; j < fine.size(); ++j) {
    const double t = fine.FrameTimeMs(j);
    if (t < cut.start_ms || t > cut.end_ms) continue;
    double power = 0.0;
    int n = 0;
    for (size_t i = j >= 5 ? j - 5 : 0; i <= j + 5 && i < fine.size(); ++i, ++n) {
      power += std::pow(10.0, fine.log_energy_db[i] / 10.0);
    }
    e.push_back(10.0 * std::log10(power / n));
  }
  double best = 0.0;
  for (size_t p = 0; p < e.size(); ++p) {
    const double left = *std::min_element(e.begin(), e.begin() + static_cast<long>(p) + 1);
    const double right = *std::min_element(e.begin() + static_cast<long>(p), e.end());
    best = std::max(best, std::min(e[p] - left, e[p] - right));
  }
  return best;
}

struct RealSpeechLimits {
  double median_error_ms;  // over all starts and ends
  double max_error_ms;
  double min_prominence_db;       // for syllables with a peak of their own
  double min_weak_prominence_db;  // for those without (the reference's own_peak = no)
};

void ExpectReferenceAlignment(const std::string& name, const RealSpeechLimits& limits) {
  const std::string path = std::string(DVM_SHARED_MEDIA) + "/mandarin/" + name + ".wav";
  if (!fs::exists(path)) GTEST_SKIP() << path << " missing";
  const std::vector<ReferenceSyllable> reference = ReadReference(name);
  ASSERT_FALSE(reference.empty());
  SegmentOptions options;
  for (const ReferenceSyllable& s : reference) options.transcript += s.pinyin + " ";
  const RecordingSegmentation r = SegmentRecording(path, options);
  const std::vector<SyllableCut>& cuts = r.segmentation.syllables;
  ASSERT_EQ(cuts.size(), reference.size());
  EXPECT_LT(r.segmentation.candidates, reference.size());  // the transcript had to split
  std::vector<double> errors;
  for (size_t i = 0; i < cuts.size(); ++i) {
    const ReferenceSyllable& ref = reference[i];
    const SyllableCut& cut = cuts[i];
    EXPECT_LT(cut.start_ms, ref.nucleus_ms) << name << " " << ref.pinyin << " #" << i;
    EXPECT_GT(cut.end_ms, ref.nucleus_ms) << name << " " << ref.pinyin << " #" << i;
    errors.push_back(std::fabs(cut.start_ms - ref.start_ms));
    errors.push_back(std::fabs(cut.end_ms - ref.end_ms));
    const double prominence = ProminenceDb(r.segmentation.features.fine, cut);
    if (ref.own_peak) {
      EXPECT_GE(prominence, limits.min_prominence_db)
          << name << " " << ref.pinyin << " #" << i << " " << cut.start_ms << "-" << cut.end_ms;
    } else {
      // No peak worth the name in the signal (see the reference file), but the cut still
      // holds the weak local maximum there is, rather than a slope that only rises.
      EXPECT_GE(prominence, limits.min_weak_prominence_db)
          << name << " " << ref.pinyin << " #" << i << " " << cut.start_ms << "-" << cut.end_ms;
    }
  }
  std::sort(errors.begin(), errors.end());
  const double median = 0.5 * (errors[errors.size() / 2] + errors[(errors.size() - 1) / 2]);
  EXPECT_LE(median, limits.median_error_ms) << name;
  EXPECT_LE(errors.back(), limits.max_error_ms) << name;
  EXPECT_EQ(r.timeline.syllables.size(), reference.size());
  model::ValidateTimeline(r.timeline);
}

// Limits: measured 18 / 69 ms (median / worst; the worst are run edges before pauses,
// placed by the detector where the reference is itself good to ±30 ms) and ≥ 4.5 dB.
TEST(SegmentRecording, AishellSentenceHasItsTwelveSyllables) {
  ExpectReferenceAlignment("aishell-BAC009S0724W0121", {25.0, 80.0, 3.0, 0.5});
}

// Measured 8 / 48 ms (the worst: zhong4|yao4, where only the duration prior knows the
// cut), ≥ 3.7 dB for the 18 syllables with a peak of their own, and 0.9 (zhong4) and
// 1.4 dB (lai2) for the two without.
TEST(SegmentRecording, PaddleSpeechSentenceHasItsTwentySyllables) {
  ExpectReferenceAlignment("paddlespeech_zh", {15.0, 60.0, 3.0, 0.5});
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
