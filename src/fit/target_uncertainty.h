#pragma once
// How closely a corpus pins each learned target down: the standard error (MW0) of every
// (viseme, parameter) target at a fitted model, from the Gauss–Newton curvature JᵀJ of the
// joint problem (every dominance, closure and silence number and c free, as in the joint
// pass) and the residual variance σ² = Σr² / (n − p). A target that the curves hardly
// move (an initial shorter than a video frame, say, whose dominance trades off against
// its target) gets a large one; compare a learned target with a reference only where it
// is small. Correlations with the other numbers count: the error is that of the target
// with everything else fitted too, not with everything else known.
//
//   dvm::fit::TargetErrors se = dvm::fit::TargetStandardErrors(compiled, all, covered,
//                                                             true, &blocks, {});
//   se["g"][1];   // the `opening` target of g, MW0

#include <map>
#include <set>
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

// `blocks` holds the fitted model (read, not changed); `visemes` are the trained ones.
TargetErrors TargetStandardErrors(const CompiledCorpus& corpus, const std::vector<size_t>& recordings,
                                  const std::set<std::string>& visemes, bool closure_free,
                                  ModelBlocks* blocks, const ProblemOptions& options);

}  // namespace dvm::fit
