#pragma once
// The staged learning of the DB-DVM parameters (SPEC §2, paper section 4):
//
//   stage 1, step 1  T_0 of every parameter from the silent frames; then the single-shape
//                    finals from the recordings made only of finals (silence–final–
//                    silence), silence and c held;
//   stage 1, step 2  silence and c from those recordings, finals held;
//                    steps 1 and 2 alternate until a round lowers the loss by less than
//                    round_tolerance (a share of the loss);
//   stage 2          the initials (and any viseme stage 1 did not see: nasal codas, finals
//                    heard only after an initial) from the remaining recordings, silence
//                    and finals held;
//   joint (optional) everything together, the α gauge fixed by holding α_L.
//
// Compound finals enter through their viseme sequences: a recording of ai4 holds the
// phones a and i, and constrains both. With c and silence held, each mouth parameter and
// each group of visemes linked by shared recordings is a problem of its own; these are
// solved on `threads` threads, and the result does not depend on how many.
//
//   dvm::fit::FitOptions options;
//   options.joint = true;
//   dvm::fit::FitResult r = dvm::fit::FitModel(corpus, dvm::model::DefaultModel(), options);
//   dvm::io::WriteModel("model.json", r.model);
//
// Every free block carries a weak prior toward the start model (ProblemOptions): where a
// viseme hardly moves a parameter the data fix only α·(T − T_0), and the prior keeps its
// dominance shape plausible so that the target stays meaningful; elsewhere it is
// negligible. Visemes the corpus does not cover keep the start model's numbers and are
// marked `trained: false`. Each trained target (and c) comes with its standard error, so
// that a user can tell a number the corpus pins down from one it barely sees. The fitter never
// prints; `progress` (optional) hears each stage start.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fit/fit_problem.h"
#include "fit/gradient_descent.h"
#include "fit/recording.h"
#include "fit/target_uncertainty.h"
#include "model/viseme_model.h"

namespace dvm::fit {

enum class Solver { kCeres, kGradientDescent };

struct FitOptions {
  Solver solver = Solver::kCeres;
  ProblemOptions problem;          // robust loss
  bool joint = false;
  int max_rounds = 8;
  double round_tolerance = 1e-3;
  bool fit_closure = true;         // learn C and W of the closure rules with their viseme
  int max_iterations = 100;        // per Ceres solve of stage 2 and the joint pass
  // Per Ceres solve within a stage-1 round: the alternation comes back to each step, so
  // a step need not converge on its own (with finals held, c creeps for hundreds of
  // iterations while barely lowering the loss).
  int round_iterations = 25;
  GradientDescentOptions gradient_descent;  // per gradient-descent solve
  int threads = 2;
  // T_0 comes from frames at least this far from any speech (all silent frames when
  // none is that far).
  double silence_margin_ms = 150.0;
  std::function<void(const std::string& stage)> progress;

  bool IsValid(std::string* why) const;
};

struct StageSummary {
  std::string name;      // stage1.finals, stage1.silence, stage2.initials, joint
  double rmse_mw = 0.0;  // over the stage's recordings, after its last solve
  double seconds = 0.0;  // wall time, summed over rounds
  int problems = 0;      // solves
  int iterations = 0;    // solver iterations, summed
  long frames = 0;       // valid (frame, parameter) pairs of the stage's recordings
};

struct FitResult {
  model::VisemeModel model;  // the learned model, `training` filled (SPEC §3)
  std::vector<StageSummary> stages;
  int rounds = 0;                    // stage-1 alternations run
  double staged_rmse_mw = 0.0;       // all recordings, after stage 2
  double staged_exponent_c = 0.0;
  double rmse_mw = 0.0;              // all recordings, final
  // Standard errors of every trained target and of c (target_uncertainty.h), also
  // written to the model's training.target_se_mw and training.exponent_c_se.
  Uncertainty uncertainty;
  std::vector<std::string> trained;  // visemes the corpus covered
  std::vector<std::string> untrained;
  double seconds = 0.0;
};

// Throws std::invalid_argument for invalid options, an invalid start model, an empty
// corpus, or a recording naming a viseme the start model lacks.
FitResult FitModel(const Corpus& corpus, const model::VisemeModel& start, const FitOptions& options);

const char* SolverName(Solver solver);        // "ceres", "gd"
const char* RobustLossName(RobustLoss loss);  // "none", "huber", "cauchy"

}  // namespace dvm::fit
