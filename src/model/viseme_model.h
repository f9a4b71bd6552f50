#pragma once
// The DB-DVM parameters (SPEC §1): per (viseme, mouth parameter) a dominance function and
// a target, per parameter the silence terms and the neutral target, one shared exponent c,
// and the bilabial closure rules. Values are in ms and in units of the neutral mouth
// width MW0.
//
//   dvm::model::VisemeModel model = dvm::model::DefaultModel();
//   std::string why;
//   if (!model.IsValid(&why)) throw std::invalid_argument(why);
//   const auto& a_width = model.visemes.at("a").at("width");

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dvm::model {

// The default mouth parameters, in SPEC order.
inline const std::vector<std::string>& DefaultParameters() {
  static const std::vector<std::string> kParameters = {"width", "opening", "upper", "lower"};
  return kParameters;
}

struct Dominance {
  double alpha = 1.0;         // > 0, magnitude at the peak
  double theta_before = 0.03; // > 0, decay rate before the peak
  double theta_after = 0.03;  // > 0, decay rate after the peak
  double offset_ms = 0.0;     // peak minus acoustic centre
  double target = 0.0;        // parameter value when this viseme fully dominates (MW0)
};

struct SilenceSide {
  double alpha = 1.0;      // > 0
  double theta = 0.02;     // > 0
  double offset_ms = 0.0;  // centre minus onset (left) or offset (right)
};

struct Silence {
  double target = 0.0;  // T_0, the parameter at rest (MW0)
  SilenceSide left;     // silence → speech
  SilenceSide right;    // speech → silence
};

struct ClosureRule {
  std::string viseme;
  std::string parameter;
  double ratio = 30.0;      // C: dominance over all other terms at the peak (> 0; paper: > 20)
  double window_ms = 40.0;  // W > 0
};

struct VisemeEntry {
  std::map<std::string, Dominance> parameters;  // one per model parameter
  bool trained = true;                          // false: the corpus did not cover it
};

struct StageReport {
  std::string name;
  double rmse_mw = 0.0;
  double seconds = 0.0;
};

// What training wrote; empty for a hand-made model. Keys this struct does not know are
// kept verbatim in `extra_json` (name → JSON text) so a read–write cycle loses nothing.
struct TrainingInfo {
  std::string solver;  // "ceres" or "gd"
  double rmse_mw = 0.0;
  std::vector<StageReport> stages;
  std::string corpus_json = "null";  // JSON value describing the corpus, kept as text
  std::string dvm_version;
  std::map<std::string, double> viseme_rmse_mw;
  std::map<std::string, std::string> extra_json;
};

struct VisemeModel {
  std::vector<std::string> parameters = DefaultParameters();
  double exponent_c = 1.0;
  std::map<std::string, Silence> silence;       // parameter → silence terms
  std::map<std::string, VisemeEntry> visemes;   // viseme → per-parameter dominance
  std::vector<ClosureRule> closure;
  std::optional<TrainingInfo> training;

  // Checks every contract of SPEC §3: a silence entry per parameter, an entry per
  // (viseme, parameter), positive α, θ, c, C, W, finite numbers, closure rules naming a
  // known viseme and parameter. On failure says which key is wrong.
  bool IsValid(std::string* why) const;

  int ParameterIndex(const std::string& name) const;  // -1 when absent
  const ClosureRule* FindClosure(const std::string& viseme, const std::string& parameter) const;
};

// A plausible hand-set model covering the whole inventory, so synthesis works before any
// training. Values are documented in default_model.cpp; they are not learned from data.
VisemeModel DefaultModel();

}  // namespace dvm::model
