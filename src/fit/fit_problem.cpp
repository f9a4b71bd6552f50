#include "fit/fit_problem.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "fit/curve_cost.h"

namespace dvm::fit {
namespace {

std::unique_ptr<ceres::LossFunction> MakeLoss(const ProblemOptions& options) {
  switch (options.robust) {
    case RobustLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(options.robust_scale_mw);
    case RobustLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(options.robust_scale_mw);
    case RobustLoss::kNone:
      break;
  }
  return nullptr;
}

}  // namespace

// Computes every residual block of the problem when Ceres announces a new point, on
// several threads, each block into its own cache; the cost functions Ceres calls then
// copy from the cache (Ceres' EvaluationCallback pattern). Ceres itself evaluates on one
// thread, so its sums always run in the same order.
class BlockEvaluator : public ceres::EvaluationCallback {
 public:
  struct Entry {
    std::unique_ptr<ceres::CostFunction> cost;
    std::vector<double*> blocks;
    std::vector<bool> active;         // free blocks: their Jacobians are wanted
    std::vector<double> point;        // the parameter values the cache holds results for
    std::vector<double> residuals;
    std::vector<std::vector<double>> jacobians;  // by block, row-major; empty when held
    bool has_jacobians = false;
    bool ok = false;

    bool AtPoint(double const* const* parameters) const;
    void Compute(bool with_jacobians);
  };

  explicit BlockEvaluator(int threads) : threads_(threads) {}

  Entry* Add(std::unique_ptr<ceres::CostFunction> cost, const std::vector<double*>& blocks,
             std::vector<bool> active) {
    auto entry = std::make_unique<Entry>();
    entry->cost = std::move(cost);
    entry->blocks = blocks;
    entry->active = std::move(active);
    entries_.push_back(std::move(entry));
    return entries_.back().get();
  }

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    const bool fresh = new_evaluation_point;
    const size_t n = entries_.size();
    const size_t threads = std::min(n, static_cast<size_t>(std::max(threads_, 1)));
    std::atomic<size_t> next{0};
    auto work = [&] {
      for (size_t i = next++; i < n; i = next++) {
        Entry& e = *entries_[i];
        if (fresh || (evaluate_jacobians && !e.has_jacobians)) e.Compute(evaluate_jacobians);
      }
    };
    std::vector<std::thread> pool;
    for (size_t t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }

 private:
  int threads_;
  std::vector<std::unique_ptr<Entry>> entries_;
};

bool BlockEvaluator::Entry::AtPoint(double const* const* parameters) const {
  if (point.empty()) return false;
  const std::vector<int32_t>& sizes = cost->parameter_block_sizes();
  size_t k = 0;
  for (size_t b = 0; b < sizes.size(); ++b) {
    for (int j = 0; j < sizes[b]; ++j) {
      if (parameters[b][j] != point[k++]) return false;
    }
  }
  return true;
}

void BlockEvaluator::Entry::Compute(bool with_jacobians) {
  const std::vector<int32_t>& sizes = cost->parameter_block_sizes();
  point.clear();
  for (size_t b = 0; b < sizes.size(); ++b) point.insert(point.end(), blocks[b], blocks[b] + sizes[b]);
  residuals.resize(static_cast<size_t>(cost->num_residuals()));
  std::vector<double*> jacobian_ptrs(sizes.size(), nullptr);
  if (with_jacobians) {
    jacobians.resize(sizes.size());
    for (size_t b = 0; b < sizes.size(); ++b) {
      if (!active[b]) continue;
      jacobians[b].resize(residuals.size() * static_cast<size_t>(sizes[b]));
      jacobian_ptrs[b] = jacobians[b].data();
    }
  }
  ok = cost->Evaluate(blocks.data(), residuals.data(), with_jacobians ? jacobian_ptrs.data() : nullptr);
  has_jacobians = with_jacobians;
}

namespace {

// What Ceres calls: the cached results when they are for this point, else a direct
// evaluation.
class CachedCost : public ceres::CostFunction {
 public:
  explicit CachedCost(BlockEvaluator::Entry* entry) : entry_(entry) {
    *mutable_parameter_block_sizes() = entry->cost->parameter_block_sizes();
    set_num_residuals(entry->cost->num_residuals());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const BlockEvaluator::Entry& e = *entry_;
    bool cached = e.AtPoint(parameters);
    if (cached && jacobians != nullptr) {
      for (size_t b = 0; b < e.blocks.size(); ++b) {
        cached = cached && (jacobians[b] == nullptr || (e.has_jacobians && e.active[b]));
      }
    }
    if (!cached) return e.cost->Evaluate(parameters, residuals, jacobians);
    if (!e.ok) return false;
    std::copy(e.residuals.begin(), e.residuals.end(), residuals);
    if (jacobians != nullptr) {
      for (size_t b = 0; b < e.blocks.size(); ++b) {
        if (jacobians[b] != nullptr) std::copy(e.jacobians[b].begin(), e.jacobians[b].end(), jacobians[b]);
      }
    }
    return true;
  }

 private:
  const BlockEvaluator::Entry* entry_;
};

}  // namespace

FitProblem::~FitProblem() = default;

void FitProblem::AddResiduals(std::unique_ptr<ceres::CostFunction> cost,
                              const std::vector<double*>& blocks) {
  std::vector<bool> active;
  for (double* b : blocks) active.push_back(free_seen_.count(b) != 0);
  BlockEvaluator::Entry* entry = evaluator_->Add(std::move(cost), blocks, std::move(active));
  problem_->AddResidualBlock(new CachedCost(entry), loss_.get(), blocks);
}

FitProblem::FitProblem(const CompiledCorpus& corpus, const std::vector<size_t>& recordings,
                       const std::vector<size_t>& parameters, const FreeSet& free,
                       ModelBlocks* blocks, const ProblemOptions& options)
    : options_(options),
      loss_(MakeLoss(options)), evaluator_(std::make_unique<BlockEvaluator>(options.threads)) {
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.evaluation_callback = evaluator_.get();
  problem_ = std::make_unique<ceres::Problem>(problem_options);

  for (size_t index : recordings) {
    const CompiledRecording& r = corpus.recordings().at(index);
    for (size_t p : parameters) {
      if (r.times_ms[p].empty()) continue;
      const double inf = std::numeric_limits<double>::infinity();
      const BlockBounds viseme_bounds =
          p < options_.target_range.size()
              ? VisemeBounds(options_.target_range[p].first, options_.target_range[p].second)
              : VisemeBounds(-inf, inf);
      std::vector<double*> used;
      std::vector<bool> slot_closure;
      std::vector<double*> closure_blocks;
      for (const std::string& viseme : r.slot_visemes) {
        const bool viseme_free = free.visemes.count(viseme) != 0;
        used.push_back(Use(blocks->Viseme(viseme, p), kVisemeBlockSize, viseme_free,
                           viseme_bounds, BlockKind::kViseme, blocks->StartViseme(viseme, p)));
        double* closure = blocks->Closure(viseme, p);
        slot_closure.push_back(closure != nullptr);
        if (closure != nullptr) {
          closure_blocks.push_back(Use(closure, kClosureBlockSize, viseme_free && free.closure,
                                       ClosureBounds(), BlockKind::kClosure,
                                       blocks->StartClosure(viseme, p)));
        }
      }
      used.insert(used.end(), closure_blocks.begin(), closure_blocks.end());
      used.push_back(Use(blocks->Silence(p), kSilenceBlockSize, free.silence, SilenceBounds(),
                         BlockKind::kSilence, blocks->StartSilence(p)));
      const double start_anchor = blocks->StartLeftAlpha(p);
      used.push_back(Use(blocks->SilenceAnchor(p), 1, free.silence_anchor, AnchorBounds(),
                         BlockKind::kAnchor, &start_anchor));
      used.push_back(Use(blocks->ExponentC(), 1, free.exponent_c, ExponentBounds(),
                         BlockKind::kExponent, nullptr));

      // Without a robust loss one block holds the recording's frames; a robust loss acts
      // on a block's squared norm, so then each frame is a block of its own.
      const std::vector<double>& times = r.times_ms[p];
      const std::vector<double>& values = r.values_mw[p];
      if (!loss_) {
        AddResiduals(std::unique_ptr<ceres::CostFunction>(
                         CurveCost::Create({r.layout, slot_closure, times, values})),
                     used);
      } else {
        for (size_t i = 0; i < times.size(); ++i) {
          AddResiduals(std::unique_ptr<ceres::CostFunction>(
                           CurveCost::Create({r.layout, slot_closure, {times[i]}, {values[i]}})),
                       used);
        }
      }
    }
  }
  for (auto& [original, copy] : held_of_) problem_->SetParameterBlockConstant(copy);
  AddPriors();
}

void FitProblem::AddPriors() {
  const double wa = options_.alpha_prior_weight;
  const double wd = options_.decay_prior_weight;
  const double wo = options_.offset_prior_scale_ms > 0.0
                        ? options_.offset_prior_weight / options_.offset_prior_scale_ms
                        : 0.0;
  for (const FreeBlock& f : free_info_) {
    std::vector<PriorTerm> terms;
    auto add = [&](int index, bool log_scale, double weight) {
      if (weight > 0.0) terms.push_back({index, log_scale, f.start[static_cast<size_t>(index)], weight});
    };
    switch (f.kind) {
      case BlockKind::kViseme:
        add(kAlpha, true, wa);
        add(kDecayBefore, true, wd);
        add(kDecayAfter, true, wd);
        add(kOffset, false, wo);
        break;
      case BlockKind::kClosure:
        add(kRatio, true, wa);
        add(kWindow, true, wa);
        break;
      case BlockKind::kSilence:
        add(kLeftDecay, true, wd);
        add(kLeftOffset, false, wo);
        add(kRightAlpha, true, wa);
        add(kRightDecay, true, wd);
        add(kRightOffset, false, wo);
        break;
      case BlockKind::kAnchor:
        add(0, true, wa);
        break;
      case BlockKind::kExponent:
        break;
    }
    if (terms.empty()) continue;
    const int size = problem_->ParameterBlockSize(f.block);
    problem_->AddResidualBlock(new BlockPrior(size, std::move(terms)), nullptr, f.block);
  }
}

double* FitProblem::Use(double* block, int size, bool free, const BlockBounds& bounds,
                        BlockKind kind, const double* start) {
  if (!free) {
    auto it = held_of_.find(block);
    if (it != held_of_.end()) return it->second;
    held_copies_.emplace_back(block, block + size);
    double* copy = held_copies_.back().data();
    held_of_[block] = copy;
    problem_->AddParameterBlock(copy, size);
    return copy;
  }
  if (free_seen_.insert(block).second) {
    free_blocks_.push_back(block);
    free_info_.push_back({block, kind, start ? std::vector<double>(start, start + size)
                                             : std::vector<double>(block, block + size)});
    problem_->AddParameterBlock(block, size);
    for (int i = 0; i < size; ++i) {
      if (std::isfinite(bounds.lower[i])) problem_->SetParameterLowerBound(block, i, bounds.lower[i]);
      if (std::isfinite(bounds.upper[i])) problem_->SetParameterUpperBound(block, i, bounds.upper[i]);
    }
  }
  return block;
}

int FitProblem::FreeParameterCount() const {
  int count = 0;
  for (double* b : free_blocks_) count += problem_->ParameterBlockSize(b);
  return count;
}

namespace {

// Records the cost of every iteration Ceres accepts, against wall time.
class TraceCallback : public ceres::IterationCallback {
 public:
  TraceCallback(SolveReport* report, std::chrono::steady_clock::time_point start)
      : report_(report), start_(start) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration == 0 || summary.step_is_successful) {
      report_->trace_seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
      report_->trace_cost.push_back(summary.cost);
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  SolveReport* report_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

SolveReport SolveWithCeres(FitProblem* problem, int max_iterations) {
  SolveReport report;
  if (problem->Empty()) return report;
  const auto start = std::chrono::steady_clock::now();
  TraceCallback trace(&report, start);
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // Small problems (one viseme, one parameter) are dense; the joint problem has hundreds
  // of parameters, each residual touching a handful of them.
  options.linear_solver_type =
      problem->FreeParameterCount() > 64 ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  // With bounds, Ceres follows every trust-region step with a projected line search that
  // costs several Jacobians; the bounds here are rarely active, so plain steps are cheaper.
  options.max_num_line_search_step_size_iterations = 0;
  options.function_tolerance = 1e-8;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-10;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.callbacks.push_back(&trace);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem->problem(), &summary);
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.iterations = static_cast<int>(summary.iterations.size());
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.message = summary.message;
  return report;
}

}  // namespace dvm::fit
