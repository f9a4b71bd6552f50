// bench_fit: what the fitter achieves on corpora whose answer is known (synthetic curves
// from a reference model, 25 fps, seeded noise; tests/fit/synthetic_corpus.h).
//
//   recovery   per reference model: held-out curve RMSE against the noiseless truth,
//              learned targets against the reference, c staged and after the joint pass
//   solvers    Ceres against the paper's gradient descent on one problem (all numbers
//              free, same corpus, same start, one run each): the time each needs to reach
//              the same loss — Ceres' final one if gradient descent gets there within its
//              budget, else the one gradient descent ended at — and their ratio
//   robust     a corpus with tracking glitches, plain against Huber loss
//   speed      the whole staged fit plus the joint pass of 400 recordings, 1 and 2 threads
//
//   bench_fit [--quick] [--only recovery|solvers|robust|speed]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "fit/compiled_corpus.h"
#include "fit/fit_problem.h"
#include "fit/gradient_descent.h"
#include "fit/model_evaluation.h"
#include "fit/staged_fitter.h"
#include "synthetic_corpus.h"

namespace {

using dvm::fit::testing::SyntheticRecording;

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU time of the whole process, all threads: what the fit costs whatever else shares the
// machine (wall time on a loaded machine says more about the neighbours).
double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::vector<std::string> TrainingLines(int copies) {
  std::vector<std::string> lines = dvm::fit::testing::Repeat(dvm::fit::testing::FinalLines(), copies);
  const auto cv = dvm::fit::testing::Repeat(dvm::fit::testing::ConsonantVowelLines(), copies);
  lines.insert(lines.end(), cv.begin(), cv.end());
  return lines;
}

// Held out: fresh durations of trained syllables, alone and in pairs with a pause.
std::vector<std::string> HeldOutLines() {
  return {"a1", "o1", "e4", "yi1", "wu3", "yu2", "er2", "ba1", "pi2", "mu4", "fu2", "du4",
          "ti2", "na1", "la1", "gu1", "ka1", "hu2", "ji1", "qu2", "xi1", "zhi1", "chi1", "shi4",
          "ri4", "zi4", "ci2", "si1", "ma1 da1", "ba1 yi1", "gu1 la1", "zhi1 wu3", "xi1 ha1"};
}

struct TargetErrors {
  double max = 0.0;
  std::string worst;
  double median = 0.0;
  int over = 0;  // > 0.03 MW0
  int count = 0;
};

TargetErrors CompareTargets(const dvm::model::VisemeModel& learned, const dvm::model::VisemeModel& reference,
                            const std::vector<std::string>& trained) {
  TargetErrors e;
  std::vector<double> all;
  for (const std::string& v : trained) {
    for (const std::string& p : reference.parameters) {
      const double d = std::fabs(learned.visemes.at(v).parameters.at(p).target -
                                 reference.visemes.at(v).parameters.at(p).target);
      all.push_back(d);
      if (d > e.max) {
        e.max = d;
        e.worst = v + "." + p;
      }
      e.over += d > 0.03 ? 1 : 0;
    }
  }
  std::sort(all.begin(), all.end());
  e.count = static_cast<int>(all.size());
  e.median = all.empty() ? 0.0 : all[all.size() / 2];
  return e;
}

void Recovery(uint32_t seed, int copies) {
  const dvm::model::VisemeModel reference = dvm::fit::testing::ReferenceModel(seed);
  dvm::fit::testing::SyntheticOptions train_options;
  train_options.seed = seed * 101 + 1;
  const auto training = dvm::fit::testing::MakeSyntheticRecordings(reference, TrainingLines(copies), train_options);
  dvm::fit::testing::SyntheticOptions held_options;
  held_options.seed = seed * 101 + 2;
  const auto held = dvm::fit::testing::MakeSyntheticRecordings(reference, HeldOutLines(), held_options);
  const dvm::fit::Corpus corpus = dvm::fit::testing::ToCorpus(training, reference.parameters);

  dvm::fit::FitOptions options;
  options.joint = true;
  const auto start = std::chrono::steady_clock::now();
  const dvm::fit::FitResult r = dvm::fit::FitModel(corpus, dvm::model::DefaultModel(), options);
  const double seconds = Seconds(start);
  options.joint = false;
  const dvm::fit::FitResult staged = dvm::fit::FitModel(corpus, dvm::model::DefaultModel(), options);

  const TargetErrors joint_targets = CompareTargets(r.model, reference, r.trained);
  const TargetErrors staged_targets = CompareTargets(staged.model, reference, staged.trained);
  std::printf("reference %u: %zu recordings (noise %.3f MW0, %.0f%% lost), %zu held out, fit %.1f s\n",
              seed, training.size(), train_options.noise_mw, 100 * train_options.lost_share, held.size(),
              seconds);
  std::printf("  exponent c: truth %.3f, staged %.3f, after the joint pass %.3f\n", reference.exponent_c,
              staged.model.exponent_c, r.model.exponent_c);
  std::printf("  training RMSE (MW0): staged %.5f, joint %.5f; the reference itself %.5f\n",
              staged.rmse_mw, r.rmse_mw,
              dvm::fit::ModelSquaredError(reference, dvm::fit::CompiledCorpus(corpus, reference),
                                          [&] {
                                            std::vector<size_t> all(corpus.recordings.size());
                                            for (size_t i = 0; i < all.size(); ++i) all[i] = i;
                                            return all;
                                          }())
                  .Rmse());
  std::printf("  held-out RMSE vs truth (MW0): staged %.5f, joint %.5f (default model %.5f) [target <= 0.005]\n",
              dvm::fit::testing::TruthRmse(staged.model, held), dvm::fit::testing::TruthRmse(r.model, held),
              dvm::fit::testing::TruthRmse(dvm::model::DefaultModel(), held));
  std::printf("  targets of %d (viseme, parameter) pairs: joint max %.4f (%s), median %.4f, %d over 0.03; "
              "staged max %.4f (%s), %d over 0.03 [target <= 0.03]\n",
              joint_targets.count, joint_targets.max, joint_targets.worst.c_str(), joint_targets.median,
              joint_targets.over, staged_targets.max, staged_targets.worst.c_str(), staged_targets.over);
  std::printf("  untrained visemes kept from the default model: %zu\n", r.untrained.size());
}

// The first time a trace reached `cost` or below; negative when it never did.
double TimeToReach(const dvm::fit::SolveReport& r, double cost) {
  for (size_t k = 0; k < r.trace_cost.size(); ++k) {
    if (r.trace_cost[k] <= cost) return r.trace_seconds[k];
  }
  return -1.0;
}

void Solvers(int copies, double budget_factor, double max_budget_s) {
  const dvm::model::VisemeModel reference = dvm::fit::testing::ReferenceModel(3);
  dvm::fit::testing::SyntheticOptions so;
  so.seed = 303;
  const auto training = dvm::fit::testing::MakeSyntheticRecordings(reference, TrainingLines(copies), so);
  const dvm::fit::Corpus corpus = dvm::fit::testing::ToCorpus(training, reference.parameters);
  const dvm::model::VisemeModel start = dvm::model::DefaultModel();
  const dvm::fit::CompiledCorpus compiled(corpus, start);
  std::vector<size_t> all(corpus.recordings.size()), parameters = {0, 1, 2, 3};
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  dvm::fit::FreeSet free;
  for (const auto& [v, e] : start.visemes) free.visemes.insert(v);
  free.silence = free.exponent_c = true;  // α_L held: the gauge
  dvm::fit::ProblemOptions po;
  po.threads = 2;

  dvm::fit::ModelBlocks ceres_blocks(start);
  dvm::fit::FitProblem ceres_problem(compiled, all, parameters, free, &ceres_blocks, po);
  const dvm::fit::SolveReport c = dvm::fit::SolveWithCeres(&ceres_problem, 1000);

  dvm::fit::ModelBlocks gd_blocks(start);
  dvm::fit::FitProblem gd_problem(compiled, all, parameters, free, &gd_blocks, po);
  dvm::fit::GradientDescentOptions gd;
  gd.max_iterations = 100000000;
  gd.function_tolerance = 0.0;
  gd.max_seconds = std::min(budget_factor * c.seconds, max_budget_s);
  const dvm::fit::SolveReport g = dvm::fit::SolveWithGradientDescent(&gd_problem, gd);

  std::printf("solvers: one problem (every number free, alpha_L held), %zu recordings, %d free numbers, "
              "%d residuals, both from the default model, 2 evaluation threads\n",
              corpus.recordings.size(), ceres_problem.FreeParameterCount(), ceres_problem.ResidualCount());
  std::printf("  ceres (Levenberg-Marquardt): cost %.6g -> %.6g in %d iterations, %.2f s (%s)\n", c.initial_cost,
              c.final_cost, c.iterations, c.seconds, c.message.c_str());
  std::printf("  gradient descent: cost %.6g -> %.6g in %d steps, %.2f s (%s)\n", g.initial_cost, g.final_cost,
              g.iterations, g.seconds, g.message.c_str());
  const double gd_reaches_ceres = TimeToReach(g, c.final_cost);
  if (gd_reaches_ceres >= 0.0) {
    const double ceres_time = TimeToReach(c, c.final_cost);
    std::printf("  same loss %.6g: ceres %.2f s, gradient descent %.2f s: ratio %.0fx [target >= 20x]\n",
                c.final_cost, ceres_time, gd_reaches_ceres, gd_reaches_ceres / ceres_time);
  } else {
    // Gradient descent never got as low as Ceres: compare at the loss it did reach.
    const double ceres_time = TimeToReach(c, g.final_cost);
    std::printf("  gradient descent never reached Ceres' final cost %.6g within %.1f s\n", c.final_cost,
                g.seconds);
    std::printf("  same loss %.6g (where gradient descent ended): ceres %.2f s, gradient descent %.2f s: "
                "ratio %.0fx [target >= 20x]\n",
                g.final_cost, ceres_time, g.seconds, g.seconds / ceres_time);
  }
}

void Robust() {
  const dvm::model::VisemeModel reference = dvm::fit::testing::ReferenceModel(5);
  dvm::fit::testing::SyntheticOptions so;
  so.seed = 505;
  so.glitch_share = 0.04;
  const auto training = dvm::fit::testing::MakeSyntheticRecordings(reference, TrainingLines(3), so);
  so.seed = 506;
  so.glitch_share = 0.0;
  const auto held = dvm::fit::testing::MakeSyntheticRecordings(reference, HeldOutLines(), so);
  const dvm::fit::Corpus corpus = dvm::fit::testing::ToCorpus(training, reference.parameters);
  std::printf("robust loss: %zu recordings with 4%% glitched frames (jumps of 0.2-0.4 MW0)\n", training.size());
  for (dvm::fit::RobustLoss loss : {dvm::fit::RobustLoss::kNone, dvm::fit::RobustLoss::kHuber,
                                    dvm::fit::RobustLoss::kCauchy}) {
    dvm::fit::FitOptions options;
    options.problem.robust = loss;
    const auto start = std::chrono::steady_clock::now();
    const dvm::fit::FitResult r = dvm::fit::FitModel(corpus, dvm::model::DefaultModel(), options);
    std::printf("  %-6s held-out RMSE vs truth %.5f MW0, %.1f s\n", dvm::fit::RobustLossName(loss),
                dvm::fit::testing::TruthRmse(r.model, held), Seconds(start));
  }
}

void Speed(size_t recordings) {
  const dvm::model::VisemeModel reference = dvm::fit::testing::ReferenceModel(9);
  std::vector<std::string> lines;
  const std::vector<std::string> one = TrainingLines(1);
  while (lines.size() < recordings) lines.push_back(one[lines.size() % one.size()]);
  dvm::fit::testing::SyntheticOptions so;
  so.seed = 909;
  const auto training = dvm::fit::testing::MakeSyntheticRecordings(reference, lines, so);
  const dvm::fit::Corpus corpus = dvm::fit::testing::ToCorpus(training, reference.parameters);
  long frames = 0;
  for (const auto& r : corpus.recordings) frames += static_cast<long>(r.times_ms.size());
  std::printf("speed: %zu recordings, %ld frames (%.0f s of video at 25 fps), tracking excluded; "
              "%u hardware threads\n",
              corpus.recordings.size(), frames, frames / 25.0, std::thread::hardware_concurrency());
  for (int threads : {1, 2}) {
    for (bool joint : {false, true}) {
      dvm::fit::FitOptions options;
      options.threads = threads;
      options.joint = joint;
      const auto start = std::chrono::steady_clock::now();
      const double cpu_start = CpuSeconds();
      const dvm::fit::FitResult r = dvm::fit::FitModel(corpus, dvm::model::DefaultModel(), options);
      const double s = Seconds(start);
      const double cpu = CpuSeconds() - cpu_start;
      std::printf("  %d thread%s, %-17s %.2f s wall, %.2f s cpu (", threads, threads == 1 ? " " : "s",
                  joint ? "staged + joint:" : "staged:", s, cpu);
      for (size_t k = 0; k < r.stages.size(); ++k) {
        std::printf("%s%s %.2f", k ? ", " : "", r.stages[k].name.c_str(), r.stages[k].seconds);
      }
      std::printf(") rmse %.5f%s\n", r.rmse_mw, threads == 2 ? " [target < 10 s on 2 cores]" : "");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_fit [--quick] [--only recovery|solvers|robust|speed]\n");
      return 2;
    }
  }
  auto run = [&](const char* section) { return only.empty() || only == section; };
  // Wall times depend on what else runs: say how busy the machine was.
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    char line[128] = {0};
    if (std::fgets(line, sizeof line, f)) std::printf("load average at start: %s", line);
    std::fclose(f);
  }
  if (run("recovery")) {
    for (uint32_t seed : {7u, 21u, 42u}) {
      Recovery(seed, quick ? 2 : 5);
      if (quick) break;
    }
  }
  if (run("solvers")) Solvers(1, 30.0, quick ? 60.0 : 180.0);
  if (run("robust") && !quick) Robust();
  if (run("speed")) Speed(quick ? 100 : 400);
  return 0;
}
