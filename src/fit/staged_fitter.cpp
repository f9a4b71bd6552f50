#include "fit/staged_fitter.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "fit/compiled_corpus.h"
#include "fit/model_blocks.h"
#include "fit/model_evaluation.h"
#include "io/curve_csv.h"
#include "io/json_text.h"

namespace dvm::fit {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// {"a": {"width": 0.0012, …}, …}; null where a target is undetermined.
std::string TargetErrorsJson(const TargetErrors& errors, const std::vector<std::string>& parameters) {
  std::string json = "{";
  for (const auto& [viseme, per_parameter] : errors) {
    json += (json.size() > 1 ? ", " : "") + io::JsonString(viseme) + ": {";
    for (size_t p = 0; p < parameters.size(); ++p) {
      json += (p > 0 ? ", " : "") + io::JsonString(parameters[p]) + ": " + io::JsonNumber(per_parameter[p]);
    }
    json += "}";
  }
  return json + "}";
}

// Runs task(0) … task(n − 1) on up to `threads` threads; rethrows the first failure (by
// task index, so the error does not depend on scheduling either).
template <typename Task>
void RunAll(size_t n, int threads, const Task& task) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < n; i = next++) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const size_t count = std::min(n, static_cast<size_t>(std::max(threads, 1)));
  std::vector<std::thread> pool;
  for (size_t t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// Visemes linked by a shared recording, with the recordings that hold any of them.
struct Group {
  std::vector<std::string> visemes;
  std::vector<size_t> recordings;
};

std::vector<Group> LinkedGroups(const CompiledCorpus& corpus, const std::vector<size_t>& recordings,
                                const std::set<std::string>& free) {
  std::map<std::string, std::string> parent;
  std::function<std::string(const std::string&)> root = [&](const std::string& v) {
    std::string& p = parent[v];
    if (p.empty() || p == v) return p = v;
    return p = root(p);
  };
  for (size_t index : recordings) {
    std::string first;
    for (const std::string& v : corpus.recordings()[index].slot_visemes) {
      if (free.count(v) == 0) continue;
      if (first.empty()) {
        first = root(v);
      } else {
        const std::string other = root(v);
        if (other != first) parent[other] = first;
      }
    }
  }
  std::map<std::string, Group> by_root;  // ordered by name: a fixed order of problems
  for (const auto& [v, p] : parent) by_root[root(v)].visemes.push_back(v);
  for (size_t index : recordings) {
    for (const std::string& v : corpus.recordings()[index].slot_visemes) {
      if (free.count(v) == 0) continue;
      by_root[root(v)].recordings.push_back(index);
      break;
    }
  }
  std::vector<Group> groups;
  for (auto& [r, g] : by_root) groups.push_back(std::move(g));
  return groups;
}

double Median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
  return m;
}

// T_0 per parameter: the median over the frames far from speech (SPEC §2, stage 1 step 1).
std::vector<double> NeutralTargets(const CompiledCorpus& corpus, double margin_ms) {
  const size_t n = corpus.parameters().size();
  std::vector<double> targets(n, std::numeric_limits<double>::quiet_NaN());
  for (size_t p = 0; p < n; ++p) {
    std::vector<double> far, near;
    for (const CompiledRecording& r : corpus.recordings()) {
      const auto& stretches = r.layout->stretches;
      for (size_t i = 0; i < r.times_ms[p].size(); ++i) {
        const double t = r.times_ms[p][i];
        double distance = std::numeric_limits<double>::infinity();
        for (const model::SpeechStretch& s : stretches) {
          if (t >= s.onset_ms && t <= s.offset_ms) distance = 0.0;
          distance = std::min({distance, std::fabs(t - s.onset_ms), std::fabs(t - s.offset_ms)});
        }
        if (distance <= 0.0) continue;
        (distance >= margin_ms ? far : near).push_back(r.values_mw[p][i]);
      }
    }
    if (!far.empty()) {
      targets[p] = Median(std::move(far));
    } else if (!near.empty()) {
      targets[p] = Median(std::move(near));
    }
  }
  return targets;
}

// Where targets may lie: the observed spread of each parameter, widened by a quarter of
// it on each side. A target far outside what the mouth ever did can only come from a
// viseme too weak to matter, whose (α, target) pair the data cannot separate.
std::vector<std::pair<double, double>> TargetRanges(const CompiledCorpus& corpus) {
  std::vector<std::pair<double, double>> ranges;
  for (size_t p = 0; p < corpus.parameters().size(); ++p) {
    std::vector<double> v;
    for (const CompiledRecording& r : corpus.recordings()) {
      v.insert(v.end(), r.values_mw[p].begin(), r.values_mw[p].end());
    }
    if (v.empty()) {
      ranges.emplace_back(-std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity());
      continue;
    }
    std::sort(v.begin(), v.end());
    const double lo = v[static_cast<size_t>(0.001 * static_cast<double>(v.size() - 1))];
    const double hi = v[static_cast<size_t>(0.999 * static_cast<double>(v.size() - 1))];
    const double margin = 0.25 * (hi - lo) + 0.02;
    ranges.emplace_back(lo - margin, hi + margin);
  }
  return ranges;
}

class StagedFit {
 public:
  StagedFit(const Corpus& corpus, const model::VisemeModel& start, const FitOptions& options)
      : options_(options), compiled_(corpus, start), blocks_(start) {
    options_.problem.target_range = TargetRanges(compiled_);
  }

  FitResult Run(const model::VisemeModel& start);

 private:
  SolveReport Solve(FitProblem* problem, int max_iterations) const {
    return options_.solver == Solver::kCeres
               ? SolveWithCeres(problem, max_iterations)
               : SolveWithGradientDescent(problem, options_.gradient_descent);
  }
  void Progress(const std::string& what) const {
    if (options_.progress) options_.progress(what);
  }
  std::vector<size_t> AllParameters() const {
    std::vector<size_t> all(compiled_.parameters().size());
    std::iota(all.begin(), all.end(), 0);
    return all;
  }
  double Rmse(const std::vector<size_t>& recordings) const {
    return ModelSquaredError(blocks_.ToModel(), compiled_, recordings).Rmse();
  }
  long Frames(const std::vector<size_t>& recordings) const;
  // One problem per (group of linked free visemes, parameter), silence and c held.
  void FitVisemes(const std::vector<size_t>& recordings, const std::set<std::string>& free,
                  int max_iterations, StageSummary* summary);
  // One problem over every parameter.
  void FitTogether(const std::vector<size_t>& recordings, const FreeSet& free, int max_iterations,
                   StageSummary* summary);

  FitOptions options_;
  CompiledCorpus compiled_;
  ModelBlocks blocks_;
};

long StagedFit::Frames(const std::vector<size_t>& recordings) const {
  long frames = 0;
  for (size_t index : recordings) {
    for (const auto& t : compiled_.recordings()[index].times_ms) frames += static_cast<long>(t.size());
  }
  return frames;
}

void StagedFit::FitVisemes(const std::vector<size_t>& recordings, const std::set<std::string>& free,
                           int max_iterations, StageSummary* summary) {
  const auto start = Clock::now();
  const std::vector<Group> groups = LinkedGroups(compiled_, recordings, free);
  const size_t parameters = compiled_.parameters().size();
  std::vector<SolveReport> reports(groups.size() * parameters);
  RunAll(reports.size(), options_.threads, [&](size_t task) {
    const Group& group = groups[task / parameters];
    FreeSet set;
    set.visemes.insert(group.visemes.begin(), group.visemes.end());
    set.closure = options_.fit_closure;
    ProblemOptions single = options_.problem;
    single.threads = 1;  // the problems themselves run side by side
    FitProblem problem(compiled_, group.recordings, {task % parameters}, set, &blocks_, single);
    reports[task] = Solve(&problem, max_iterations);
  });
  for (const SolveReport& r : reports) summary->iterations += r.iterations;
  summary->problems += static_cast<int>(reports.size());
  summary->seconds += SecondsSince(start);
}

void StagedFit::FitTogether(const std::vector<size_t>& recordings, const FreeSet& free,
                            int max_iterations, StageSummary* summary) {
  const auto start = Clock::now();
  ProblemOptions together = options_.problem;
  together.threads = options_.threads;
  FitProblem problem(compiled_, recordings, AllParameters(), free, &blocks_, together);
  const SolveReport r = Solve(&problem, max_iterations);
  summary->iterations += r.iterations;
  summary->problems += 1;
  summary->seconds += SecondsSince(start);
}

FitResult StagedFit::Run(const model::VisemeModel& start) {
  const auto started = Clock::now();
  FitResult result;
  std::vector<size_t> stage1, stage2, all;
  for (size_t i = 0; i < compiled_.recordings().size(); ++i) {
    (compiled_.recordings()[i].only_finals ? stage1 : stage2).push_back(i);
    all.push_back(i);
  }
  std::set<std::string> stage1_visemes, stage2_visemes;
  for (size_t i : stage1) {
    for (const auto& v : compiled_.recordings()[i].slot_visemes) stage1_visemes.insert(v);
  }
  for (size_t i : stage2) {
    for (const auto& v : compiled_.recordings()[i].slot_visemes) {
      if (stage1_visemes.count(v) == 0) stage2_visemes.insert(v);
    }
  }

  const std::vector<double> neutral = NeutralTargets(compiled_, options_.silence_margin_ms);
  for (size_t p = 0; p < neutral.size(); ++p) {
    if (std::isfinite(neutral[p])) blocks_.Silence(p)[kSilenceTarget] = neutral[p];
  }

  if (!stage1.empty()) {
    StageSummary finals{"stage1.finals"}, silence{"stage1.silence"};
    finals.frames = silence.frames = Frames(stage1);
    double previous = std::numeric_limits<double>::infinity();
    FreeSet silence_set;
    silence_set.silence = silence_set.silence_anchor = silence_set.exponent_c = true;
    for (int round = 1; round <= options_.max_rounds; ++round) {
      result.rounds = round;
      Progress("stage 1, round " + std::to_string(round) + ": finals");
      FitVisemes(stage1, stage1_visemes, options_.round_iterations, &finals);
      finals.rmse_mw = Rmse(stage1);
      Progress("stage 1, round " + std::to_string(round) + ": silence and c");
      FitTogether(stage1, silence_set, options_.round_iterations, &silence);
      silence.rmse_mw = Rmse(stage1);
      const double loss = silence.rmse_mw * silence.rmse_mw;
      if (round > 1 && !(previous - loss > options_.round_tolerance * previous)) break;
      previous = loss;
    }
    result.stages.push_back(finals);
    result.stages.push_back(silence);
  }
  if (!stage2.empty()) {
    StageSummary initials{"stage2.initials"};
    initials.frames = Frames(stage2);
    Progress("stage 2: initials");
    FitVisemes(stage2, stage2_visemes, options_.max_iterations, &initials);
    initials.rmse_mw = Rmse(stage2);
    result.stages.push_back(initials);
  }
  result.staged_rmse_mw = Rmse(all);
  result.staged_exponent_c = *blocks_.ExponentC();

  std::set<std::string> covered = stage1_visemes;
  covered.insert(stage2_visemes.begin(), stage2_visemes.end());
  FreeSet everything;
  everything.visemes = covered;
  everything.closure = options_.fit_closure;
  everything.silence = everything.exponent_c = true;
  everything.silence_anchor = false;  // the α gauge
  if (options_.joint) {
    StageSummary joint{"joint"};
    joint.frames = Frames(all);
    Progress("joint refinement");
    FitTogether(all, everything, options_.max_iterations, &joint);
    joint.rmse_mw = Rmse(all);
    result.stages.push_back(joint);
  }

  result.model = blocks_.ToModel();
  for (auto& [name, entry] : result.model.visemes) {
    entry.trained = covered.count(name) != 0;
    if (entry.trained) {
      result.trained.push_back(name);
    } else {
      entry.parameters = start.visemes.at(name).parameters;
      result.untrained.push_back(name);
    }
  }
  result.rmse_mw = ModelSquaredError(result.model, compiled_, all).Rmse();
  result.uncertainty =
      EstimateUncertainty(compiled_, all, AllParameters(), everything, &blocks_, options_.problem);
  result.seconds = SecondsSince(started);

  model::TrainingInfo info;
  info.solver = SolverName(options_.solver);
  info.rmse_mw = result.rmse_mw;
  for (const StageSummary& s : result.stages) info.stages.push_back({s.name, s.rmse_mw, s.seconds});
  info.corpus_json = "{\"recordings\": " + std::to_string(compiled_.recordings().size()) +
                     ", \"frames\": " + std::to_string(compiled_.FrameCount()) + "}";
  info.dvm_version = DVM_VERSION;
  info.viseme_rmse_mw = VisemeRmse(result.model, compiled_);
  info.extra_json["target_se_mw"] = TargetErrorsJson(result.uncertainty.target_se_mw, compiled_.parameters());
  info.extra_json["exponent_c_se"] = io::JsonNumber(result.uncertainty.exponent_c_se);
  info.extra_json["rounds"] = std::to_string(result.rounds);
  info.extra_json["robust_loss"] = io::JsonString(RobustLossName(options_.problem.robust));
  if (options_.joint) {
    info.extra_json["staged"] = "{\"rmse_mw\": " + io::FormatNumber(result.staged_rmse_mw) +
                                ", \"exponent_c\": " + io::FormatNumber(result.staged_exponent_c) + "}";
  }
  result.model.training = info;
  return result;
}

}  // namespace

bool FitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (max_rounds < 1) return fail("max_rounds must be at least 1");
  if (!(round_tolerance >= 0.0)) return fail("round_tolerance must not be negative");
  if (max_iterations < 1 || round_iterations < 1) return fail("iteration limits must be at least 1");
  if (gradient_descent.max_iterations < 1) return fail("gradient-descent iterations must be at least 1");
  if (threads < 1) return fail("threads must be at least 1");
  if (problem.robust != RobustLoss::kNone && !(problem.robust_scale_mw > 0.0)) {
    return fail("the robust loss scale must be positive");
  }
  if (!(silence_margin_ms >= 0.0)) return fail("silence_margin_ms must not be negative");
  return true;
}

const char* SolverName(Solver solver) {
  return solver == Solver::kCeres ? "ceres" : "gd";
}

const char* RobustLossName(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
    case RobustLoss::kNone:
      break;
  }
  return "none";
}

FitResult FitModel(const Corpus& corpus, const model::VisemeModel& start, const FitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("fit options: " + why);
  if (!start.IsValid(&why)) throw std::invalid_argument("start model: " + why);
  if (corpus.recordings.empty()) throw std::invalid_argument("the corpus holds no recording");
  StagedFit fit(corpus, start, options);
  return fit.Run(start);
}

}  // namespace dvm::fit
