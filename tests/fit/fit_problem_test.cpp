#include "fit/fit_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "fit/model_evaluation.h"
#include "synthetic_corpus.h"

namespace dvm::fit {
namespace {

struct Data {
  model::VisemeModel reference = testing::ReferenceModel(11);
  Corpus corpus;
  std::vector<size_t> all;
  explicit Data(const std::vector<std::string>& lines, testing::SyntheticOptions options = {}) {
    corpus = testing::ToCorpus(testing::MakeSyntheticRecordings(reference, lines, options), reference.parameters);
    for (size_t i = 0; i < corpus.recordings.size(); ++i) all.push_back(i);
  }
};

TEST(FitProblem, SolvesTheFreeBlocksAndLeavesTheHeldOnesAlone) {
  Data d({"a1", "a4", "yi1", "ba1"});
  const model::VisemeModel start = model::DefaultModel();
  const CompiledCorpus compiled(d.corpus, start);
  ModelBlocks blocks(start);
  FreeSet free;
  free.visemes = {"a"};
  FitProblem problem(compiled, d.all, {1}, free, &blocks, {});
  EXPECT_FALSE(problem.Empty());
  EXPECT_EQ(problem.FreeParameterCount(), kVisemeBlockSize);

  const std::vector<double> i_before(blocks.Viseme("i", 1), blocks.Viseme("i", 1) + kVisemeBlockSize);
  const double c_before = *blocks.ExponentC();
  const SolveReport r = SolveWithCeres(&problem, 50);
  EXPECT_LT(r.final_cost, 0.5 * r.initial_cost);
  EXPECT_GT(r.iterations, 1);
  EXPECT_EQ(0, std::memcmp(i_before.data(), blocks.Viseme("i", 1), sizeof(double) * kVisemeBlockSize));
  EXPECT_EQ(*blocks.ExponentC(), c_before);
  // a's opening target comes out near the reference's.
  EXPECT_NEAR(blocks.Viseme("a", 1)[kTarget], d.reference.visemes["a"].parameters["opening"].target, 0.03);
}

TEST(FitProblem, NothingFreeOrNoDataIsEmpty) {
  Data d({"a1"});
  const CompiledCorpus compiled(d.corpus, model::DefaultModel());
  ModelBlocks blocks(model::DefaultModel());
  FreeSet free;
  free.visemes = {"u"};  // not in the recording
  FitProblem problem(compiled, d.all, {0}, free, &blocks, {});
  EXPECT_TRUE(problem.Empty());
  EXPECT_EQ(SolveWithCeres(&problem, 10).iterations, 0);
}

TEST(FitProblem, TheSameBitsWhateverTheEvaluationThreads) {
  Data d({"a1", "ba1", "yi1", "du4", "wu3", "zhi1"});
  const model::VisemeModel start = model::DefaultModel();
  const CompiledCorpus compiled(d.corpus, start);
  std::vector<model::VisemeModel> results;
  for (int threads : {1, 2, 3}) {
    ModelBlocks blocks(start);
    FreeSet free;
    free.visemes = {"a", "b", "i", "d", "u", "zh", "ii"};
    free.silence = free.exponent_c = true;
    ProblemOptions options;
    options.threads = threads;
    FitProblem problem(compiled, d.all, {0, 1, 2, 3}, free, &blocks, options);
    SolveWithCeres(&problem, 15);
    results.push_back(blocks.ToModel());
  }
  for (size_t k = 1; k < results.size(); ++k) {
    EXPECT_EQ(results[k].exponent_c, results[0].exponent_c);
    for (const auto& [name, entry] : results[0].visemes) {
      for (const auto& [p, dom] : entry.parameters) {
        const model::Dominance& o = results[k].visemes.at(name).parameters.at(p);
        EXPECT_EQ(o.alpha, dom.alpha);
        EXPECT_EQ(o.theta_before, dom.theta_before);
        EXPECT_EQ(o.offset_ms, dom.offset_ms);
        EXPECT_EQ(o.target, dom.target) << name << "." << p;
      }
    }
  }
}

TEST(FitProblem, BoundsHoldAndTargetsStayInTheirRange) {
  Data d({"a1", "a4"});
  const model::VisemeModel start = model::DefaultModel();
  const CompiledCorpus compiled(d.corpus, start);
  ModelBlocks blocks(start);
  FreeSet free;
  free.visemes = {"a"};
  ProblemOptions options;
  options.target_range = {{0.0, 2.0}, {0.0, 0.3}, {0.0, 2.0}, {0.0, 2.0}};  // a's opening wants ~0.45
  FitProblem problem(compiled, d.all, {1}, free, &blocks, options);
  SolveWithCeres(&problem, 50);
  EXPECT_LE(blocks.Viseme("a", 1)[kTarget], 0.3);
  EXPECT_GT(blocks.Viseme("a", 1)[kAlpha], 0.0);
  EXPECT_GT(blocks.Viseme("a", 1)[kDecayBefore], 0.0);
}

TEST(FitProblem, RobustLossResistsGlitchedFrames) {
  testing::SyntheticOptions glitchy;
  glitchy.glitch_share = 0.08;
  glitchy.seed = 5;
  Data d({"a1", "a4", "a2", "a3"}, glitchy);
  const model::VisemeModel start = model::DefaultModel();
  const CompiledCorpus compiled(d.corpus, start);
  const double truth = d.reference.visemes["a"].parameters["opening"].target;
  std::map<RobustLoss, double> error;
  for (RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    ModelBlocks blocks(start);
    FreeSet free;
    free.visemes = {"a"};
    ProblemOptions options;
    options.robust = loss;
    options.robust_scale_mw = 0.02;
    FitProblem problem(compiled, d.all, {1}, free, &blocks, options);
    EXPECT_EQ(problem.ResidualCount(), static_cast<int>(compiled.recordings()[0].times_ms[1].size() +
                                                         compiled.recordings()[1].times_ms[1].size() +
                                                         compiled.recordings()[2].times_ms[1].size() +
                                                         compiled.recordings()[3].times_ms[1].size()) +
                                           4);  // + the priors on α, both decays, offset
    SolveWithCeres(&problem, 100);
    error[loss] = std::fabs(blocks.Viseme("a", 1)[kTarget] - truth);
  }
  EXPECT_LT(error[RobustLoss::kHuber], error[RobustLoss::kNone]);
  EXPECT_LT(error[RobustLoss::kCauchy], error[RobustLoss::kNone]);
  EXPECT_LT(error[RobustLoss::kCauchy], 0.01);
}

// A viseme whose target equals the neutral one shows nothing of its dominance in that
// parameter: the data fix only α·(T − T_0) ≈ 0. The weak priors must keep α, the decays
// and the peak where the start model has them, so that the target stays meaningful
// instead of running off behind a dominance that sees no frame.
TEST(FitProblem, PriorsHoldTheDominanceOfAVisemeThatDoesNotMoveAParameter) {
  model::VisemeModel reference = testing::ReferenceModel(7);
  reference.visemes["e"].parameters["width"].target = reference.silence["width"].target;
  testing::SyntheticOptions options;
  options.seed = 17;
  const Corpus corpus = testing::ToCorpus(
      testing::MakeSyntheticRecordings(reference, testing::Repeat({"e4", "e1", "e2"}, 2), options),
      reference.parameters);
  const model::VisemeModel start = model::DefaultModel();
  const CompiledCorpus compiled(corpus, start);
  ModelBlocks blocks(start);
  FreeSet free;
  free.visemes = {"e"};
  std::vector<size_t> all(corpus.recordings.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  // With the prior weights at 0 the decays here come out 16× and 200× the start's.
  FitProblem problem(compiled, all, {0}, free, &blocks, {});
  SolveWithCeres(&problem, 100);
  const double* e = blocks.Viseme("e", 0);
  const double* e0 = blocks.StartViseme("e", 0);
  EXPECT_NEAR(e[kTarget], reference.visemes["e"].parameters["width"].target, 0.01);
  EXPECT_LT(std::fabs(e[kOffset] - e0[kOffset]), 50.0);
  for (int k : {kAlpha, kDecayBefore, kDecayAfter}) {
    EXPECT_LT(std::fabs(std::log(e[k] / e0[k])), std::log(2.0)) << "coordinate " << k;
  }
}

}  // namespace
}  // namespace dvm::fit
