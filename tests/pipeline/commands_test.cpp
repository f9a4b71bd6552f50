// dvm train / eval / batch as programs: exit codes, bad-line messages, outputs.

#include <gtest/gtest.h>

#include <filesystem>

#include "../apps/run_program.h"
#include "../io/temp_dir.h"
#include "io/atomic_file.h"
#include "io/model_json.h"
#include "pair_corpus.h"

namespace dvm::pipeline {
namespace {

class Commands : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(std::string(DVM_BIN_DIR) + "/dvm-train")) GTEST_SKIP() << "dvm-train not built";
    pairs_ = testing::WritePairCorpus(testing::SampleReferenceModel(), {"a1", "o1", "ba1", "ma1"},
                                      dir_.File("c"), 21);
  }
  dvm::testing::TempDir dir_;
  testing::PairCorpus pairs_;
};

TEST_F(Commands, TrainReportsBadLinesAndStillWritesTheModel) {
  io::WriteFileAtomically(dir_.File("c/m.tsv"), pairs_.manifest_text + "gone.mp4\ta1\n" +
                                                    pairs_.names[0] + ".track.csv|" + pairs_.names[0] +
                                                    ".TextGrid\ta1 zz7\n");
  const auto r = dvm::testing::RunDvm("train " + dir_.File("c/m.tsv") + " -o " + dir_.File("model.json"),
                                      dir_.path().string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("m.tsv:5: gone.mp4: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("m.tsv:6: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("zz7"), std::string::npos) << r.err;
  const model::VisemeModel m = io::ReadModel(dir_.File("model.json"));
  ASSERT_TRUE(m.training.has_value());
  EXPECT_EQ(m.training->solver, "ceres");
  EXPECT_NE(m.training->corpus_json.find("\"recordings\":4"), std::string::npos) << m.training->corpus_json;
  EXPECT_FALSE(m.visemes.at("zh").trained);
  EXPECT_TRUE(m.visemes.at("b").trained);

  // --strict: any bad line fails and writes nothing.
  const auto strict = dvm::testing::RunDvm(
      "train --strict " + dir_.File("c/m.tsv") + " -o " + dir_.File("strict.json"), dir_.path().string());
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(dir_.File("strict.json")));
}

TEST_F(Commands, NothingTrainableExitsOneAndWritesNothing) {
  io::WriteFileAtomically(dir_.File("m.tsv"), "gone.mp4\ta1\n");
  const auto r = dvm::testing::RunDvm("train " + dir_.File("m.tsv") + " -o " + dir_.File("model.json"),
                                      dir_.path().string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("no trainable recording"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_.File("model.json")));
}

TEST_F(Commands, BatchModelIsByteIdenticalWhateverJobsAndEvalWritesAReport) {
  const std::string base = "batch " + pairs_.manifest_path + " --cache " + dir_.File("cache");
  const auto one = dvm::testing::RunDvm(base + " -o " + dir_.File("m1.json") + " --jobs 1", dir_.path().string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const auto two = dvm::testing::RunDvm(base + " -o " + dir_.File("m2.json") + " --jobs 2", dir_.path().string());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(io::ReadFile(dir_.File("m1.json")), io::ReadFile(dir_.File("m2.json")));
  EXPECT_EQ(dvm::testing::RunDvm(base + " --shard 1/2 -o " + dir_.File("x.json"), dir_.path().string()).exit_code, 2);
  EXPECT_EQ(dvm::testing::RunDvm(base + " --shard 3/2", dir_.path().string()).exit_code, 2);

  const auto eval = dvm::testing::RunDvm("eval --model " + dir_.File("m1.json") + " " + pairs_.manifest_path +
                                             " --report " + dir_.File("r.json"),
                                         dir_.path().string());
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find(pairs_.names[2]), std::string::npos) << eval.out;
  EXPECT_NE(io::ReadFile(dir_.File("r.json")).find("\"format\": \"dvm-eval\""), std::string::npos);
}

}  // namespace
}  // namespace dvm::pipeline
