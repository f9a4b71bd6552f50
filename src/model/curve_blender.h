#pragma once
// A whole curve at once: the double-precision path of Synthesize. Same terms, formulas
// and pruning bound as Blender (blend.h), evaluated term by term over chunks of samples so
// that every inner loop runs over contiguous times and vectorises. Blender remains the
// reference (and the only path for Jets and for per-term weights); tests hold the two
// together.
//
//   std::vector<double> curve;
//   dvm::model::BlendCurve(layout, terms, times_ms, &curve);

#include <vector>

#include "model/blend.h"

namespace dvm::model {

// times_ms must be non-decreasing (throws std::invalid_argument otherwise).
void BlendCurve(const UtteranceLayout& layout, const ParameterTerms<double>& terms,
                const std::vector<double>& times_ms, std::vector<double>* out,
                BlendOptions options = {});

}  // namespace dvm::model
