#include "fit/model_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/synthesis.h"
#include "synthetic_corpus.h"

namespace dvm::fit {
namespace {

TEST(EvaluateModel, TheTruthScoresZeroAndAnotherModelItsDistance) {
  const model::VisemeModel reference = testing::ReferenceModel(3);
  testing::SyntheticOptions options;
  options.noise_mw = 0.0;
  options.lost_share = 0.0;
  const auto recordings = testing::MakeSyntheticRecordings(reference, {"a1", "ba1"}, options);
  const Corpus corpus = testing::ToCorpus(recordings, reference.parameters);
  const CompiledCorpus compiled(corpus, reference);

  const EvaluationReport truth = EvaluateModel(reference, compiled);
  ASSERT_EQ(truth.recordings.size(), 2u);
  // MW0 from the silent frames equals the reference's rest width up to the frames that
  // are already moving, so the truth is exact to rounding of that median.
  EXPECT_LT(truth.all.rmse_mw, 1e-3);
  for (const ParameterScore& s : truth.recordings[1].parameters) EXPECT_GT(s.correlation, 0.999);

  const model::VisemeModel other = model::DefaultModel();
  const EvaluationReport report = EvaluateModel(other, compiled);
  EXPECT_GT(report.all.rmse_mw, 0.005);
  // The pooled RMSE is what ModelSquaredError says, and is the frames' RMSE by hand.
  const SquaredError e = ModelSquaredError(other, compiled, {0, 1});
  EXPECT_NEAR(e.Rmse(), report.all.rmse_mw, 1e-12);
  double sum = 0.0;
  long n = 0;
  for (size_t k = 0; k < 2; ++k) {
    const model::Curves c = model::Synthesize(other, recordings[k].timeline, recordings[k].truth.times_ms);
    for (size_t p = 0; p < 4; ++p) {
      for (size_t i = 0; i < c.times_ms.size(); ++i) {
        const double d = c.values[p][i] - corpus.recordings[k].values_mw[p][i];
        sum += d * d;
        ++n;
      }
    }
  }
  EXPECT_NEAR(report.all.rmse_mw, std::sqrt(sum / static_cast<double>(n)), 1e-12);
  EXPECT_EQ(report.all.frames, n);
}

TEST(EvaluateModel, ConstantCurvesHaveNoCorrelation) {
  model::VisemeModel flat = model::DefaultModel();
  for (auto& [name, entry] : flat.visemes) {
    for (auto& [p, d] : entry.parameters) d.target = flat.silence.at(p).target;
  }
  const auto recordings = testing::MakeSyntheticRecordings(testing::ReferenceModel(4), {"a1"}, {});
  const Corpus corpus = testing::ToCorpus(recordings, flat.parameters);
  const EvaluationReport r = EvaluateModel(flat, CompiledCorpus(corpus, flat));
  EXPECT_TRUE(std::isnan(r.recordings[0].parameters[1].correlation));
  EXPECT_GT(r.recordings[0].parameters[1].rmse_mw, 0.05);  // a's opening never shows
}

TEST(VisemeRmse, ScoresTheFramesInsideEachVisemesPhones) {
  const model::VisemeModel reference = testing::ReferenceModel(3);
  testing::SyntheticOptions options;
  options.noise_mw = 0.0;
  options.lost_share = 0.0;
  const auto recordings = testing::MakeSyntheticRecordings(reference, {"a1", "yi1"}, options);
  const Corpus corpus = testing::ToCorpus(recordings, reference.parameters);
  model::VisemeModel wrong_a = reference;
  wrong_a.visemes["a"].parameters["opening"].target += 0.2;
  const auto rmse = VisemeRmse(wrong_a, CompiledCorpus(corpus, reference));
  ASSERT_EQ(rmse.size(), 2u);
  EXPECT_GT(rmse.at("a"), 0.05);
  EXPECT_LT(rmse.at("i"), 1e-3);
}

}  // namespace
}  // namespace dvm::fit
