#pragma once
// How closely a corpus pins each learned target down: the standard error (MW0) of every
// (viseme, parameter) target at a fitted model, from the Gauss–Newton curvature JᵀJ of the
// joint problem (every dominance, closure and silence number and c free, as in the joint
// pass) and the residual variance σ² = Σr² / (n − p). A target that the curves hardly
// move (an initial shorter than a video frame, say, whose dominance trades off against
// its target) gets a large one; compare a learned target with a reference only where it
// is small. Correlations with the other numbers count: the error is that of the target
// with everything else fitted too, not with everything else known. The exponent c gets
// one the same way.
//
//   dvm::fit::Uncertainty u = dvm::fit::EstimateUncertainty(compiled, recordings, {0, 1, 2, 3},
//                                                           joint_set, &blocks, {});
//   u.target_se_mw["g"][1];   // the `opening` target of g, MW0
//   u.exponent_c_se;

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "fit/compiled_corpus.h"
#include "fit/fit_problem.h"
#include "fit/model_blocks.h"

namespace dvm::fit {

// viseme → one standard error per model parameter (MW0); NaN where the corpus leaves a
// target undetermined (no residual depends on it, the curves do not bend with it, or
// there are fewer residuals than numbers).
using TargetErrors = std::map<std::string, std::vector<double>>;

struct Uncertainty {
  TargetErrors target_se_mw;
  double exponent_c_se = std::numeric_limits<double>::quiet_NaN();
};

// The problem is FitProblem's over `recordings` and `parameters` with `free` (the joint
// pass's set: its visemes are the ones reported); `blocks` holds the fitted model (read,
// not changed).
Uncertainty EstimateUncertainty(const CompiledCorpus& corpus, const std::vector<size_t>& recordings,
                                const std::vector<size_t>& parameters, const FreeSet& free,
                                ModelBlocks* blocks, const ProblemOptions& options);

}  // namespace dvm::fit
