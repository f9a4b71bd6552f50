#include "model/synthesis.h"

#include "model/curve_blender.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace dvm::model {

CompiledUtterance CompileUtterance(const VisemeModel& model, const Timeline& timeline) {
  ValidateTimeline(timeline);
  CompiledUtterance compiled;
  std::map<std::string, int> slots;
  for (size_t i = 0; i < timeline.phones.size(); ++i) {
    const Phone& p = timeline.phones[i];
    if (IsSilence(p.viseme)) continue;
    auto it = slots.find(p.viseme);
    if (it == slots.end()) {
      if (model.visemes.count(p.viseme) == 0) {
        throw std::invalid_argument("phone " + std::to_string(i + 1) + " at " +
                                    std::to_string(p.start_ms) + " ms: viseme '" + p.viseme +
                                    "' is not in the model");
      }
      it = slots.emplace(p.viseme, static_cast<int>(compiled.slot_visemes.size())).first;
      compiled.slot_visemes.push_back(p.viseme);
    }
    compiled.layout.phones.push_back({0.5 * (p.start_ms + p.end_ms), it->second});
  }
  compiled.layout.stretches = SpeechStretches(timeline);
  return compiled;
}

ParameterTerms<double> TermsForParameter(const VisemeModel& model,
                                         const std::vector<std::string>& slot_visemes,
                                         const std::string& parameter) {
  auto silence_it = model.silence.find(parameter);
  if (silence_it == model.silence.end()) {
    throw std::invalid_argument("model has no silence entry for parameter '" + parameter + "'");
  }
  const Silence& s = silence_it->second;
  ParameterTerms<double> terms;
  terms.exponent_c = model.exponent_c;
  terms.silence = {s.target,
                   std::log(s.left.alpha),  s.left.theta,  s.left.offset_ms,
                   std::log(s.right.alpha), s.right.theta, s.right.offset_ms};
  for (const std::string& name : slot_visemes) {
    const Dominance& d = model.visemes.at(name).parameters.at(parameter);
    VisemeTerms<double> v{std::log(d.alpha), d.theta_before, d.theta_after, d.offset_ms,
                          d.target, false, 0.0, 0.0};
    if (const ClosureRule* rule = model.FindClosure(name, parameter)) {
      v.has_closure = true;
      v.closure_ratio = rule->ratio;
      v.closure_window_ms = rule->window_ms;
    }
    terms.visemes.push_back(v);
  }
  return terms;
}

std::vector<double> RegularTimes(double start_ms, double end_ms, double step_ms) {
  if (!(step_ms > 0.0) || !std::isfinite(start_ms) || !std::isfinite(end_ms)) {
    throw std::invalid_argument("time grid needs finite bounds and a positive step");
  }
  std::vector<double> times;
  if (end_ms < start_ms) return times;
  const auto count = static_cast<size_t>(std::floor((end_ms - start_ms) / step_ms + 1e-3)) + 1;
  times.reserve(count);
  for (size_t i = 0; i < count; ++i) times.push_back(start_ms + static_cast<double>(i) * step_ms);
  return times;
}

Curves Synthesize(const VisemeModel& model, const Timeline& timeline,
                  const std::vector<double>& times_ms, BlendOptions options) {
  const CompiledUtterance compiled = CompileUtterance(model, timeline);
  Curves curves;
  curves.times_ms = times_ms;
  curves.parameters = model.parameters;
  curves.values.resize(model.parameters.size());
  for (size_t p = 0; p < model.parameters.size(); ++p) {
    const ParameterTerms<double> terms =
        TermsForParameter(model, compiled.slot_visemes, model.parameters[p]);
    if (std::is_sorted(times_ms.begin(), times_ms.end())) {
      BlendCurve(compiled.layout, terms, times_ms, &curves.values[p], options);
    } else {
      Blender<double> blend(compiled.layout, terms, options);
      std::vector<double>& out = curves.values[p];
      out.resize(times_ms.size());
      for (size_t i = 0; i < times_ms.size(); ++i) out[i] = blend.At(times_ms[i]);
    }
  }
  return curves;
}

std::vector<DominanceTrace> TraceDominance(const VisemeModel& model, const Timeline& timeline,
                                           const std::string& parameter,
                                           const std::vector<double>& times_ms,
                                           double min_share) {
  const CompiledUtterance compiled = CompileUtterance(model, timeline);
  const ParameterTerms<double> terms =
      TermsForParameter(model, compiled.slot_visemes, parameter);
  Blender<double> blend(compiled.layout, terms);

  auto key_of = [](TermId id) { return std::make_pair(static_cast<int>(id.kind), id.index); };
  std::map<std::pair<int, int>, size_t> row_of;
  std::vector<DominanceTrace> traces;
  std::vector<TermWeight> weights;
  for (size_t i = 0; i < times_ms.size(); ++i) {
    blend.At(times_ms[i], &weights);
    for (const TermWeight& w : weights) {
      auto it = row_of.find(key_of(w.id));
      if (it == row_of.end()) {
        if (w.weight < min_share) continue;
        DominanceTrace trace;
        trace.id = w.id;
        trace.label = w.id.kind == TermKind::kPhone
                          ? compiled.slot_visemes[compiled.layout.phones[w.id.index].viseme_slot]
                          : std::string(kSilence);
        trace.share.assign(times_ms.size(), 0.0);
        it = row_of.emplace(key_of(w.id), traces.size()).first;
        traces.push_back(std::move(trace));
      }
      traces[it->second].share[i] = w.weight;
    }
  }
  return traces;
}

}  // namespace dvm::model
