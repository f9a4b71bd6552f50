#pragma once
// Synthesis of mouth-parameter curves from a model and a phone timeline (double
// precision), built on the same Blender the fitter differentiates.
//
//   auto model = dvm::model::DefaultModel();
//   auto timeline = dvm::model::LayOutSyllables(dvm::model::ParsePinyinList("ni3 hao3"), {});
//   auto times = dvm::model::RegularTimes(0.0, dvm::model::TimelineEndMs(timeline), 10.0);
//   dvm::model::Curves curves = dvm::model::Synthesize(model, timeline, times);
//   // curves.values[p][i]: parameter p (model order) at times[i], in MW0.

#include <string>
#include <vector>

#include "model/blend.h"
#include "model/timeline.h"
#include "model/viseme_model.h"

namespace dvm::model {

struct Curves {
  std::vector<double> times_ms;
  std::vector<std::string> parameters;
  std::vector<std::vector<double>> values;  // [parameter][sample]
};

// The timeline reduced to what the blend needs: speech phones by viseme slot, stretches.
// slot_visemes[k] names the viseme of slot k (each viseme once, in first-use order).
struct CompiledUtterance {
  UtteranceLayout layout;
  std::vector<std::string> slot_visemes;
};

// Throws std::invalid_argument naming the phone when its viseme is not in the model.
CompiledUtterance CompileUtterance(const VisemeModel& model, const Timeline& timeline);

// The numbers of `parameter` for the given slots, as the Blender takes them.
ParameterTerms<double> TermsForParameter(const VisemeModel& model,
                                         const std::vector<std::string>& slot_visemes,
                                         const std::string& parameter);

// start, start + step, … up to and including end (within step / 1000).
std::vector<double> RegularTimes(double start_ms, double end_ms, double step_ms);

Curves Synthesize(const VisemeModel& model, const Timeline& timeline,
                  const std::vector<double>& times_ms, BlendOptions options = {});

// The share of every term in the blend of one parameter over time, for plots: one row
// per term that ever reaches min_share.
struct DominanceTrace {
  std::string label;  // viseme name, "sil" for silence terms
  TermId id;
  std::vector<double> share;  // by sample, 0..1
};
std::vector<DominanceTrace> TraceDominance(const VisemeModel& model, const Timeline& timeline,
                                           const std::string& parameter,
                                           const std::vector<double>& times_ms,
                                           double min_share = 1e-3);

}  // namespace dvm::model
