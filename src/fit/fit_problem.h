#pragma once
// One least-squares problem of the staged fit: the residuals of some recordings and mouth
// parameters (CurveCost), with some blocks of a ModelBlocks free and the rest held.
//
//   dvm::fit::FreeSet free;
//   free.visemes = {"a"};
//   dvm::fit::FitProblem problem(compiled, {0, 1}, {0}, free, &blocks, {});
//   dvm::fit::SolveReport r = dvm::fit::SolveWithCeres(&problem, 100);
//
// Free blocks are bounded (model_blocks.h) and written in place by the solver. Held blocks
// are copied into the problem, so problems that share held numbers can be solved on
// separate threads while others change theirs.

#include <ceres/ceres.h>

#include <deque>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "fit/compiled_corpus.h"
#include "fit/model_blocks.h"

namespace dvm::fit {

enum class RobustLoss { kNone, kHuber, kCauchy };

// Which numbers may change; everything else is held.
struct FreeSet {
  std::set<std::string> visemes;  // their (viseme, parameter) blocks
  bool closure = true;            // … and the closure blocks of those visemes
  bool silence = false;           // T_0, θ_L, l, α_R, θ_R, r of each parameter
  bool silence_anchor = false;    // α_L: leave held whenever every other α is free
  bool exponent_c = false;
};

struct ProblemOptions {
  RobustLoss robust = RobustLoss::kNone;
  double robust_scale_mw = 0.02;  // residual size where the robust loss starts to bend
  // Threads that evaluate the residual blocks. Each block is computed on its own and
  // Ceres sums them in a fixed order on one thread, so the result has the same bits
  // whatever the count.
  int threads = 1;
  // Weak priors toward the start model on every free block (curve_cost.h BlockPrior; 0
  // turns one off). They decide only what the data leave open — the dominance of a
  // viseme that hardly moves a parameter — and the reported RMSE never includes them.
  double alpha_prior_weight = 0.01;   // per nat of α / α_start (also closure C and W)
  double decay_prior_weight = 0.01;   // per nat of φ / φ_start (decays at 100 ms)
  double offset_prior_weight = 0.01;  // per offset_prior_scale_ms of peak or centre offset
  double offset_prior_scale_ms = 50.0;
  // Per parameter (model order), the range a target may take (MW0); empty: unbounded.
  std::vector<std::pair<double, double>> target_range;
};

class BlockEvaluator;

class FitProblem {
 public:
  FitProblem(const CompiledCorpus& corpus, const std::vector<size_t>& recordings,
             const std::vector<size_t>& parameters, const FreeSet& free, ModelBlocks* blocks,
             const ProblemOptions& options);
  ~FitProblem();
  FitProblem(const FitProblem&) = delete;
  FitProblem& operator=(const FitProblem&) = delete;

  ceres::Problem& problem() { return *problem_; }
  // The free blocks that some residual depends on, in the order they were first met.
  const std::vector<double*>& free_blocks() const { return free_blocks_; }
  int FreeParameterCount() const;
  int ResidualCount() const { return problem_->NumResiduals(); }
  // Nothing to solve: no residual or no free block.
  bool Empty() const { return free_blocks_.empty() || problem_->NumResiduals() == 0; }

 private:
  enum class BlockKind { kViseme, kClosure, kSilence, kAnchor, kExponent };
  struct FreeBlock {
    double* block;
    BlockKind kind;
    std::vector<double> start;  // the start model's numbers, as the block lays them out
  };

  double* Use(double* block, int size, bool free, const BlockBounds& bounds, BlockKind kind,
              const double* start);

  ProblemOptions options_;

  void AddPriors();
  void AddResiduals(std::unique_ptr<ceres::CostFunction> cost, const std::vector<double*>& blocks);

  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<BlockEvaluator> evaluator_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<double*> free_blocks_;
  std::set<double*> free_seen_;
  std::vector<FreeBlock> free_info_;
  std::deque<std::vector<double>> held_copies_;
  std::map<double*, double*> held_of_;
};

struct SolveReport {
  double initial_cost = 0.0;  // ½ Σ ρ(r²), Ceres' convention
  double final_cost = 0.0;
  int iterations = 0;
  double seconds = 0.0;
  std::string message;
  // The cost after the start and after every accepted step, with the wall time since the
  // solve began (s): how fast each solver gets where (bench_fit).
  std::vector<double> trace_seconds;
  std::vector<double> trace_cost;
};

// Levenberg–Marquardt with bounds; single-threaded, so the same input always gives the
// same bits (parallelism comes from solving independent problems at once).
SolveReport SolveWithCeres(FitProblem* problem, int max_iterations);

}  // namespace dvm::fit
