#include "pipeline/evaluation_report.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../io/temp_dir.h"
#include "io/atomic_file.h"
#include "pair_corpus.h"

namespace dvm::pipeline {
namespace {

TEST(EvaluationReport, ScoresEachRecordingAndWritesValidJsonWithBadLines) {
  dvm::testing::TempDir dir;
  const auto reference = testing::SampleReferenceModel();
  const auto pairs = testing::WritePairCorpus(reference, {"a1", "ba1"}, dir.File("c"), 4);
  io::WriteFileAtomically(dir.File("c/m.tsv"), pairs.manifest_text + "gone.mp4\ta1\n");
  const Manifest manifest = ReadManifest(dir.File("c/m.tsv"));
  const BuildResult built = BuildCorpus(manifest, {});
  ASSERT_EQ(built.used, 2);

  // The reference scores (almost) zero; the default model does not.
  const fit::EvaluationReport exact = EvaluateCorpus(reference, built);
  EXPECT_LT(exact.all.rmse_mw, 1e-5);
  const fit::EvaluationReport report = EvaluateCorpus(model::DefaultModel(), built);
  EXPECT_GT(report.all.rmse_mw, 1e-3);
  ASSERT_EQ(report.recordings.size(), 2u);

  const std::string table = FormatEvaluationTable(report, built);
  EXPECT_NE(table.find(pairs.names[1]), std::string::npos);
  EXPECT_NE(table.find("all"), std::string::npos);

  const auto json = nlohmann::json::parse(FormatEvaluationJson(report, built, "m.json", "m.tsv"));
  EXPECT_EQ(json["format"], "dvm-eval");
  ASSERT_EQ(json["recordings"].size(), 2u);
  EXPECT_EQ(json["recordings"][1]["line"], 2);
  EXPECT_NEAR(json["recordings"][1]["parameters"]["opening"]["rmse_mw"].get<double>(),
              report.recordings[1].parameters[1].rmse_mw, 1e-12);
  EXPECT_NEAR(json["rmse_mw"].get<double>(), report.all.rmse_mw, 1e-12);
  ASSERT_EQ(json["bad_lines"].size(), 1u);
  EXPECT_EQ(json["bad_lines"][0]["line"], 3);
}

TEST(EvaluationReport, AnEmptyCorpusIsAnError) {
  EXPECT_THROW(EvaluateCorpus(model::DefaultModel(), BuildResult{}), std::invalid_argument);
}

}  // namespace
}  // namespace dvm::pipeline
