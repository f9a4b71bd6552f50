#pragma once
// Small models and timelines with round numbers, so expected values can be worked by hand.

#include "model/synthesis.h"
#include "model/viseme_model.h"

namespace dvm::model::testing {

// One parameter "opening"; silence α 1, θ 0.02, l −60, r +60, T0 0; c = 1.
// Visemes: a (α 1, θ 0.03/0.03, T 0.45), b (α 1, θ 0.05/0.05, T 0), i (α 1, θ 0.04, T 0.1).
inline VisemeModel HandModel() {
  VisemeModel m;
  m.parameters = {"opening"};
  m.exponent_c = 1.0;
  m.silence["opening"] = {0.0, {1.0, 0.02, -60.0}, {1.0, 0.02, 60.0}};
  m.visemes["a"].parameters["opening"] = {1.0, 0.03, 0.03, 0.0, 0.45};
  m.visemes["b"].parameters["opening"] = {1.0, 0.05, 0.05, 0.0, 0.0};
  m.visemes["i"].parameters["opening"] = {1.0, 0.04, 0.04, 0.0, 0.1};
  return m;
}

inline double Synth1(const VisemeModel& m, const Timeline& t, double time_ms,
                     BlendOptions options = {}) {
  return Synthesize(m, t, {time_ms}, options).values[0][0];
}

}  // namespace dvm::model::testing
