#include "model/viseme_model.h"

#include <algorithm>
#include <cmath>

namespace dvm::model {
namespace {

bool Fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

int VisemeModel::ParameterIndex(const std::string& name) const {
  auto it = std::find(parameters.begin(), parameters.end(), name);
  return it == parameters.end() ? -1 : static_cast<int>(it - parameters.begin());
}

const ClosureRule* VisemeModel::FindClosure(const std::string& viseme,
                                            const std::string& parameter) const {
  for (const ClosureRule& rule : closure) {
    if (rule.viseme == viseme && rule.parameter == parameter) return &rule;
  }
  return nullptr;
}

bool VisemeModel::IsValid(std::string* why) const {
  if (parameters.empty()) return Fail(why, "parameters: the list is empty");
  for (size_t i = 0; i < parameters.size(); ++i) {
    if (parameters[i].empty()) return Fail(why, "parameters[" + std::to_string(i) + "]: empty name");
    if (std::count(parameters.begin(), parameters.end(), parameters[i]) > 1) {
      return Fail(why, "parameters: '" + parameters[i] + "' is listed twice");
    }
  }
  if (!Positive(exponent_c)) return Fail(why, "exponent_c: must be a positive number");

  for (const std::string& p : parameters) {
    auto it = silence.find(p);
    if (it == silence.end()) return Fail(why, "silence." + p + ": missing");
    const Silence& s = it->second;
    const std::string key = "silence." + p;
    if (!std::isfinite(s.target)) return Fail(why, key + ".target: not a finite number");
    for (const auto& [side, value] : {std::pair{"left", &s.left}, std::pair{"right", &s.right}}) {
      const std::string side_key = key + "." + side;
      if (!Positive(value->alpha)) return Fail(why, side_key + ".alpha: must be positive");
      if (!Positive(value->theta)) return Fail(why, side_key + ".theta: must be positive");
      if (!std::isfinite(value->offset_ms)) return Fail(why, side_key + ".offset_ms: not a finite number");
    }
  }
  for (const auto& [name, _] : silence) {
    if (ParameterIndex(name) < 0) return Fail(why, "silence." + name + ": not a model parameter");
  }

  for (const auto& [viseme, entry] : visemes) {
    if (viseme.empty()) return Fail(why, "visemes: empty viseme name");
    if (viseme == "sil") return Fail(why, "visemes.sil: silence is modelled by the silence terms");
    for (const std::string& p : parameters) {
      auto it = entry.parameters.find(p);
      const std::string key = "visemes." + viseme + "." + p;
      if (it == entry.parameters.end()) return Fail(why, key + ": missing");
      const Dominance& d = it->second;
      if (!Positive(d.alpha)) return Fail(why, key + ".alpha: must be positive");
      if (!Positive(d.theta_before)) return Fail(why, key + ".theta_before: must be positive");
      if (!Positive(d.theta_after)) return Fail(why, key + ".theta_after: must be positive");
      if (!std::isfinite(d.offset_ms)) return Fail(why, key + ".offset_ms: not a finite number");
      if (!std::isfinite(d.target)) return Fail(why, key + ".target: not a finite number");
    }
    for (const auto& [p, _] : entry.parameters) {
      if (ParameterIndex(p) < 0) {
        return Fail(why, "visemes." + viseme + "." + p + ": not a model parameter");
      }
    }
  }

  for (size_t i = 0; i < closure.size(); ++i) {
    const ClosureRule& rule = closure[i];
    const std::string key = "closure[" + std::to_string(i) + "]";
    if (visemes.count(rule.viseme) == 0) {
      return Fail(why, key + ".viseme: unknown viseme '" + rule.viseme + "'");
    }
    if (ParameterIndex(rule.parameter) < 0) {
      return Fail(why, key + ".parameter: unknown parameter '" + rule.parameter + "'");
    }
    if (!Positive(rule.ratio)) return Fail(why, key + ".C: must be positive");
    if (!Positive(rule.window_ms)) return Fail(why, key + ".window_ms: must be positive");
    for (size_t j = 0; j < i; ++j) {
      if (closure[j].viseme == rule.viseme && closure[j].parameter == rule.parameter) {
        return Fail(why, key + ": repeats the rule for (" + rule.viseme + ", " + rule.parameter + ")");
      }
    }
  }
  return true;
}

}  // namespace dvm::model
