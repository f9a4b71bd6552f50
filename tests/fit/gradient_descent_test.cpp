#include "fit/gradient_descent.h"

#include <gtest/gtest.h>

#include "synthetic_corpus.h"

namespace dvm::fit {
namespace {

TEST(GradientDescent, DescendsWithinBoundsButCeresGoesFurther) {
  const model::VisemeModel reference = testing::ReferenceModel(2);
  const Corpus corpus =
      testing::ToCorpus(testing::MakeSyntheticRecordings(reference, {"a1", "a4", "e1"}, {}), reference.parameters);
  const model::VisemeModel start = model::DefaultModel();
  const CompiledCorpus compiled(corpus, start);
  FreeSet free;
  free.visemes = {"a", "e"};

  ModelBlocks gd_blocks(start);
  FitProblem gd_problem(compiled, {0, 1, 2}, {1}, free, &gd_blocks, {});
  GradientDescentOptions options;
  options.max_iterations = 300;
  int traced = 0;
  double last = 1e300;
  bool monotone = true;
  options.trace = [&](double, double cost) {
    ++traced;
    monotone = monotone && cost <= last;
    last = cost;
  };
  const SolveReport g = SolveWithGradientDescent(&gd_problem, options);
  EXPECT_LT(g.final_cost, 0.5 * g.initial_cost);
  EXPECT_EQ(traced, g.iterations);
  EXPECT_TRUE(monotone);
  for (const char* v : {"a", "e"}) {
    const double* b = gd_blocks.Viseme(v, 1);
    EXPECT_GE(b[kAlpha], VisemeBounds(0, 1).lower[kAlpha]);
    EXPECT_GE(b[kDecayBefore], VisemeBounds(0, 1).lower[kDecayBefore]);
  }

  ModelBlocks ceres_blocks(start);
  FitProblem ceres_problem(compiled, {0, 1, 2}, {1}, free, &ceres_blocks, {});
  const SolveReport c = SolveWithCeres(&ceres_problem, 100);
  EXPECT_EQ(c.initial_cost, g.initial_cost);  // the same loss from the same start
  EXPECT_LE(c.final_cost, g.final_cost);

  // Both traces run from the start cost to the final one, in time order, never rising.
  for (const SolveReport* r : {&g, &c}) {
    ASSERT_FALSE(r->trace_cost.empty());
    ASSERT_EQ(r->trace_cost.size(), r->trace_seconds.size());
    EXPECT_EQ(r->trace_cost.front(), r->initial_cost);
    EXPECT_DOUBLE_EQ(r->trace_cost.back(), r->final_cost);
    for (size_t k = 1; k < r->trace_cost.size(); ++k) {
      EXPECT_LE(r->trace_cost[k], r->trace_cost[k - 1]);
      EXPECT_GE(r->trace_seconds[k], r->trace_seconds[k - 1]);
    }
  }
  EXPECT_EQ(g.trace_cost.size(), static_cast<size_t>(g.iterations) + 1);
}

TEST(GradientDescent, StopsAtTheTimeLimit) {
  const model::VisemeModel reference = testing::ReferenceModel(2);
  const Corpus corpus = testing::ToCorpus(testing::MakeSyntheticRecordings(reference, {"a1"}, {}), reference.parameters);
  const CompiledCorpus compiled(corpus, model::DefaultModel());
  ModelBlocks blocks(model::DefaultModel());
  FreeSet free;
  free.visemes = {"a"};
  FitProblem problem(compiled, {0}, {0, 1, 2, 3}, free, &blocks, {});
  GradientDescentOptions options;
  options.max_iterations = 100000000;
  options.function_tolerance = 0.0;
  options.max_seconds = 0.2;
  const SolveReport r = SolveWithGradientDescent(&problem, options);
  EXPECT_LT(r.seconds, 2.0);
  EXPECT_TRUE(r.message == "time limit" || r.message == "no descent step left") << r.message;
}

}  // namespace
}  // namespace dvm::fit
