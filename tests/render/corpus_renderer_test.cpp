#include "render/corpus_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "../io/temp_dir.h"
#include "av_probe.h"
#include "io/atomic_file.h"
#include "io/curve_csv.h"
#include "io/labels.h"
#include "io/model_json.h"
#include "model/synthesis.h"

namespace dvm::render {
namespace {

std::vector<std::string> Names(const std::vector<CorpusRecording>& recordings) {
  std::vector<std::string> names;
  for (const auto& r : recordings) names.push_back(r.name);
  return names;
}

TEST(SyllableList, GroupsAsThePaperAndNamesEachRecording) {
  const auto recordings = ParseSyllableList(
      "# comment\n"
      "ba1\n"
      "a1   # a final alone\n"
      "\n"
      "ai4\n"
      "lü4 zhuang1\n"
      "ba1\n"
      "yu2\n",
      "list.txt");
  EXPECT_EQ(Names(recordings), (std::vector<std::string>{"final_a1", "final_yu2", "cv_ba1", "cv_lv4_zhuang1",
                                                         "cv_ba1_2", "other_ai4"}));
  EXPECT_EQ(recordings[0].group, "final");
  EXPECT_EQ(recordings[2].group, "cv");
  EXPECT_EQ(recordings[5].group, "other");
  const std::string manifest = FormatManifest(recordings);
  EXPECT_NE(manifest.find("final_a1.mp4\ta1\n"), std::string::npos);
  EXPECT_NE(manifest.find("cv_lv4_zhuang1.mp4\tlü4 zhuang1\n"), std::string::npos);
  EXPECT_LT(manifest.find("# group final"), manifest.find("# group cv"));
}

TEST(SyllableList, BadSyllableNamesFileAndLine) {
  try {
    ParseSyllableList("ba1\nma1 xyz3\n", "list.txt");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("list.txt:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseSyllableList("# nothing\n\n", "empty.txt"), std::invalid_argument);
}

TEST(RenderCorpus, WritesVideosLabelsTruthAndManifestThatAgree) {
  testing::TempDir dir;
  const auto recordings = ParseSyllableList("a1\nshi4\n", "list.txt");
  CorpusOptions options;
  options.render.scene.width_px = 160;
  options.render.scene.height_px = 120;
  options.render.scene.mouth_width_px = 40.0;
  options.render.scene.noise_sigma = 1.0;
  options.speech.lead_ms = 250.0;
  options.speech.tail_ms = 250.0;
  const model::VisemeModel model = model::DefaultModel();
  const std::string out = (dir.path() / "corpus").string();
  const CorpusReport report = RenderCorpus(recordings, model, options, out);
  ASSERT_EQ(report.recordings.size(), 2u);
  EXPECT_EQ(io::ReadFile(out + "/manifest.tsv"), FormatManifest(recordings));

  for (size_t k = 0; k < recordings.size(); ++k) {
    const std::string stem = out + "/" + recordings[k].name;
    const model::Timeline labels = io::ReadLabels(stem + ".TextGrid");
    std::vector<std::string> phones;
    for (const auto& p : labels.phones) phones.push_back(p.viseme);
    EXPECT_EQ(phones, k == 0 ? (std::vector<std::string>{"sil", "a", "sil"})
                             : (std::vector<std::string>{"sil", "sh", "ii", "sil"}));
    ASSERT_EQ(labels.syllables.size(), 1u);
    EXPECT_GE(labels.syllables[0].start_ms, options.speech.lead_ms);

    // The soundtrack is the whole of espeak's speech, which the labels cover; the video
    // spans it frame by frame.
    const testing::ProbedVideo v = testing::ProbeVideo(stem + ".mp4");
    const double duration_ms = model::TimelineEndMs(labels);
    EXPECT_EQ(v.audio_rate_hz, 22050);
    EXPECT_EQ(v.audio_samples, std::llround(duration_ms * 22050 / 1000.0));
    const auto times = FrameTimesMs(duration_ms, media::FrameRate{25, 1});
    EXPECT_EQ(v.video_pts.size(), times.size());
    EXPECT_EQ(report.recordings[k].frames, static_cast<long>(times.size()));

    // The truth is the reference model along the written labels.
    const io::Track truth = io::ReadTrack(stem + ".truth.csv");
    ASSERT_EQ(truth.frames.size(), times.size());
    const model::Curves expected = model::Synthesize(model, labels, times);
    for (size_t i = 0; i < times.size(); ++i) {
      EXPECT_NEAR(truth.frames[i].extra[1], expected.values[1][i], 1e-6) << recordings[k].name << " frame " << i;
    }
  }
}

TEST(RenderCorpus, AFailingRecordingIsNamed) {
  testing::TempDir dir;
  model::VisemeModel model = model::DefaultModel();
  model.visemes.erase("sh");
  try {
    const CorpusOptions options;
    RenderCorpus(ParseSyllableList("shi4\n", "list.txt"), model, options, dir.path().string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cv_shi4"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.File("manifest.tsv")));
}

TEST(SampleCorpus, RecipeCoversTheInventoryWithAValidReferenceModel) {
  const std::string folder = std::string(DVM_SOURCE_DIR) + "/samples/corpus/";
  const model::VisemeModel model = io::ReadModel(folder + "reference_model.json");
  std::string why;
  ASSERT_TRUE(model.IsValid(&why)) << why;
  EXPECT_NE(io::FormatModel(model), io::FormatModel(model::DefaultModel()));  // a model of its own
  EXPECT_DOUBLE_EQ(model.silence.at("width").target, 1.0);                  // MW0 is the rest width

  const auto recordings = ReadSyllableList(folder + "syllables.txt");
  std::set<std::string> groups, visemes;
  for (const auto& r : recordings) {
    groups.insert(r.group);
    for (const auto& s : r.syllables) {
      if (!s.initial.empty()) visemes.insert(s.initial);
      for (const auto& part : s.final_visemes) visemes.insert(part.viseme);
    }
    model::CompileUtterance(model, model::LayOutSyllables(r.syllables, {}));  // throws on a gap
  }
  EXPECT_EQ(groups, (std::set<std::string>{"final", "cv"}));
  for (const auto& v : model::InitialVisemes()) EXPECT_TRUE(visemes.count(v)) << "initial " << v;
  for (const auto& v : model::FinalVisemes()) EXPECT_TRUE(visemes.count(v)) << "final " << v;
  EXPECT_LE(recordings.size(), 80u);  // small enough to build in well under a minute
}

}  // namespace
}  // namespace dvm::render
