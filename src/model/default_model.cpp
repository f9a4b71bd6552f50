#include "model/viseme_model.h"

namespace dvm::model {
namespace {

// Hand-set targets in MW0 for (width, opening, upper, lower), read off typical frontal
// mouths: open vowels drop the jaw (a), rounded ones narrow the mouth (o, u, ü), spread
// ones widen it (i, -i), bilabials close it. They make synthesis usable before training;
// a trained model replaces them.
struct HandSet {
  const char* viseme;
  double width, opening, upper, lower;
  double alpha, theta, offset_ms;
};

constexpr HandSet kHandSet[] = {
    // single-shape finals: dominant, slowly decaying
    {"a", 0.95, 0.45, 0.18, 0.42, 1.0, 0.025, 0.0},
    {"o", 0.70, 0.30, 0.17, 0.32, 1.0, 0.025, 0.0},
    {"e", 0.98, 0.22, 0.15, 0.28, 1.0, 0.025, 0.0},
    {"i", 1.08, 0.08, 0.12, 0.18, 1.0, 0.025, 0.0},
    {"u", 0.62, 0.08, 0.16, 0.20, 1.0, 0.025, 0.0},
    {"v", 0.64, 0.06, 0.15, 0.18, 1.0, 0.025, 0.0},
    {"er", 0.88, 0.18, 0.15, 0.25, 1.0, 0.025, 0.0},
    {"ii", 1.02, 0.06, 0.12, 0.17, 1.0, 0.025, 0.0},
    // initials: weaker and shorter, so the following final colours them
    {"b", 0.98, 0.00, 0.12, 0.14, 1.0, 0.05, 0.0},
    {"p", 0.98, 0.00, 0.12, 0.14, 1.0, 0.05, 0.0},
    {"m", 0.98, 0.00, 0.12, 0.14, 1.0, 0.05, 0.0},
    {"f", 1.00, 0.04, 0.12, 0.10, 0.8, 0.05, 0.0},
    {"d", 0.98, 0.12, 0.13, 0.20, 0.5, 0.05, 0.0},
    {"t", 0.98, 0.12, 0.13, 0.20, 0.5, 0.05, 0.0},
    {"n", 0.98, 0.12, 0.13, 0.20, 0.5, 0.05, 0.0},
    {"l", 0.98, 0.14, 0.13, 0.22, 0.5, 0.05, 0.0},
    {"g", 0.97, 0.16, 0.14, 0.24, 0.4, 0.05, 0.0},
    {"k", 0.97, 0.16, 0.14, 0.24, 0.4, 0.05, 0.0},
    {"h", 0.97, 0.16, 0.14, 0.24, 0.4, 0.05, 0.0},
    {"j", 1.05, 0.06, 0.12, 0.17, 0.6, 0.05, 0.0},
    {"q", 1.05, 0.06, 0.12, 0.17, 0.6, 0.05, 0.0},
    {"x", 1.05, 0.06, 0.12, 0.17, 0.6, 0.05, 0.0},
    {"zh", 0.85, 0.08, 0.15, 0.19, 0.6, 0.05, 0.0},
    {"ch", 0.85, 0.08, 0.15, 0.19, 0.6, 0.05, 0.0},
    {"sh", 0.85, 0.08, 0.15, 0.19, 0.6, 0.05, 0.0},
    {"r", 0.85, 0.08, 0.15, 0.19, 0.6, 0.05, 0.0},
    {"z", 1.03, 0.05, 0.12, 0.16, 0.6, 0.05, 0.0},
    {"c", 1.03, 0.05, 0.12, 0.16, 0.6, 0.05, 0.0},
    {"s", 1.03, 0.05, 0.12, 0.16, 0.6, 0.05, 0.0},
};

// The neutral mouth: MW0 wide by definition, lips together.
constexpr double kRest[] = {1.0, 0.0, 0.12, 0.14};

}  // namespace

VisemeModel DefaultModel() {
  VisemeModel model;
  model.parameters = DefaultParameters();
  model.exponent_c = 1.0;
  for (size_t p = 0; p < model.parameters.size(); ++p) {
    Silence s;
    s.target = kRest[p];
    s.left = {1.0, 0.02, -60.0};   // the mouth leaves rest 60 ms before the sound starts
    s.right = {1.0, 0.02, 60.0};   // and returns 60 ms after it ends
    model.silence[model.parameters[p]] = s;
  }
  for (const HandSet& h : kHandSet) {
    VisemeEntry entry;
    const double targets[] = {h.width, h.opening, h.upper, h.lower};
    for (size_t p = 0; p < model.parameters.size(); ++p) {
      entry.parameters[model.parameters[p]] = {h.alpha, h.theta, h.theta, h.offset_ms, targets[p]};
    }
    model.visemes[h.viseme] = entry;
  }
  for (const char* bilabial : {"b", "p", "m"}) {
    model.closure.push_back({bilabial, "opening", 30.0, 40.0});
  }
  return model;
}

}  // namespace dvm::model
