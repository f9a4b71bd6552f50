#include "pipeline/corpus_builder.h"

#include <gtest/gtest.h>

#include <fstream>

#include "../io/temp_dir.h"
#include "fit/compiled_corpus.h"
#include "fit/model_evaluation.h"
#include "fit/staged_fitter.h"
#include "io/atomic_file.h"
#include "pair_corpus.h"

namespace dvm::pipeline {
namespace {

bool Mentions(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(BuildCorpus, ReadyPairsBecomeRecordingsInMW0) {
  dvm::testing::TempDir dir;
  const auto reference = testing::SampleReferenceModel();
  const auto pairs = testing::WritePairCorpus(reference, {"a1", "ba1 ma1"}, dir.File("c"), 3, 90.0);
  const BuildResult r = BuildCorpus(ReadManifest(pairs.manifest_path), {});
  ASSERT_EQ(r.used, 2);
  EXPECT_EQ(r.failed, 0);
  EXPECT_TRUE(r.bad_lines.empty());
  ASSERT_EQ(r.corpus.recordings.size(), 2u);
  const fit::Recording& rec = r.corpus.recordings[1];
  EXPECT_EQ(rec.name, pairs.names[1]);
  EXPECT_NEAR(rec.mw0_px, 90.0, 0.01);  // the reference's rest width is 1 MW0
  EXPECT_EQ(r.corpus.parameters, reference.parameters);
  // The curve in MW0 is the reference's: the fitter at the reference loses nothing.
  const fit::CompiledCorpus compiled(r.corpus, reference);
  EXPECT_LT(fit::EvaluateModel(reference, compiled).all.rmse_mw, 1e-5);
  EXPECT_EQ(r.corpus_sha256.size(), 64u);
}

TEST(BuildCorpus, BadPairsAreReportedWithLineAndReasonAndTheRestAreUsed) {
  dvm::testing::TempDir dir;
  const auto reference = testing::SampleReferenceModel();
  const auto pairs = testing::WritePairCorpus(reference, {"a1", "o1", "ba1"}, dir.File("c"), 5);
  {
    std::ofstream(dir.File("c/garbage.track.csv")) << "frame,time_ms,width\n0,zero,1\n";
  }
  const std::string text = pairs.manifest_text +                      // lines 1-3
                           "missing.track.csv|missing.TextGrid\ta1\n"  // 4
                           "garbage.track.csv|" + pairs.names[0] + ".TextGrid\ta1\n"  // 5
                           + pairs.names[1] + ".track.csv|" + pairs.names[1] + ".TextGrid\tbo1 xx9\n"  // 6
                           + pairs.names[2] + ".track.csv|" + pairs.names[0] + ".TextGrid\tba1 ba1\n";  // 7
  io::WriteFileAtomically(dir.File("c/mixed.tsv"), text);
  const Manifest manifest = ReadManifest(dir.File("c/mixed.tsv"));
  const BuildResult r = BuildCorpus(manifest, {});
  EXPECT_EQ(r.used, 3);
  ASSERT_EQ(r.bad_lines.size(), 4u);
  EXPECT_EQ(r.bad_lines[0].line, 4);
  EXPECT_TRUE(Mentions(r.bad_lines[0].reason, "missing.track.csv")) << r.bad_lines[0].reason;
  EXPECT_EQ(r.bad_lines[1].line, 5);
  EXPECT_TRUE(Mentions(r.bad_lines[1].reason, "garbage.track.csv")) << r.bad_lines[1].reason;
  EXPECT_EQ(r.bad_lines[2].line, 6);
  EXPECT_TRUE(Mentions(r.bad_lines[2].reason, "xx9")) << r.bad_lines[2].reason;
  EXPECT_EQ(r.bad_lines[3].line, 7);
  EXPECT_TRUE(Mentions(r.bad_lines[3].reason, "syllables")) << r.bad_lines[3].reason;
  for (const fit::Recording& rec : r.corpus.recordings) EXPECT_GT(rec.ValidCount(), 0);
}

TEST(BuildCorpus, NothingUsableIsAnEmptyCorpusNotAThrow) {
  dvm::testing::TempDir dir;
  io::WriteFileAtomically(dir.File("m.tsv"), "nothing.mp4\ta1\n");
  const BuildResult r = BuildCorpus(ReadManifest(dir.File("m.tsv")), {});
  EXPECT_EQ(r.used, 0);
  ASSERT_EQ(r.bad_lines.size(), 1u);
  EXPECT_TRUE(Mentions(r.bad_lines[0].reason, "nothing.mp4")) << r.bad_lines[0].reason;
}

TEST(BuildCorpus, RejectsBadOptionsAndShards) {
  BuildOptions o;
  o.jobs = 0;
  EXPECT_THROW(BuildCorpus({}, o), std::invalid_argument);
  int k = 0, n = 0;
  ParseShard("2/3", &k, &n);
  EXPECT_EQ(k, 1);
  EXPECT_EQ(n, 3);
  EXPECT_THROW(ParseShard("0/3", &k, &n), std::invalid_argument);
  EXPECT_THROW(ParseShard("4/3", &k, &n), std::invalid_argument);
  EXPECT_THROW(ParseShard("1/2x", &k, &n), std::invalid_argument);
}

// The fitter learns from ready pairs what the reference drew: curves of held-out
// recordings within 0.005 MW0 (issue 6, "truth tracks and labels given directly").
TEST(BuildCorpus, FitFromTruthPairsRecoversHeldOutCurves) {
  dvm::testing::TempDir dir;
  const auto reference = testing::SampleReferenceModel();
  const std::vector<std::string> train = {"a1", "a4", "o1", "e4", "yi1", "wu3", "yu2", "er2",
                                          "ba1", "pa1 po1", "ma1", "da1", "ta1", "na1"};
  const auto pairs = testing::WritePairCorpus(reference, train, dir.File("train"), 11);
  const auto held = testing::WritePairCorpus(reference, {"ba4 da1", "mo1", "ne2 ta4"}, dir.File("held"), 12);
  const BuildResult built = BuildCorpus(ReadManifest(pairs.manifest_path), {});
  ASSERT_EQ(built.used, static_cast<int>(train.size()));
  fit::FitOptions options;
  options.joint = true;
  const fit::FitResult fitted = fit::FitModel(built.corpus, model::DefaultModel(), options);
  const BuildResult test = BuildCorpus(ReadManifest(held.manifest_path), {});
  ASSERT_EQ(test.used, 3);
  const fit::CompiledCorpus compiled(test.corpus, fitted.model);
  const double rmse = fit::EvaluateModel(fitted.model, compiled).all.rmse_mw;
  EXPECT_LT(rmse, 0.005);
  const fit::CompiledCorpus start(test.corpus, model::DefaultModel());
  EXPECT_GT(fit::EvaluateModel(model::DefaultModel(), start).all.rmse_mw, 2 * rmse);
}

}  // namespace
}  // namespace dvm::pipeline
