#include "model/normalisation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dvm::model {

double NeutralMouthWidthPx(const std::vector<double>& times_ms,
                           const std::vector<double>& width_px, const std::vector<bool>& valid,
                           const Timeline& timeline) {
  if (times_ms.size() != width_px.size() || times_ms.size() != valid.size()) {
    throw std::invalid_argument("times, widths and validity differ in length");
  }
  const std::vector<SpeechStretch> stretches = SpeechStretches(timeline);
  std::vector<double> silent;
  size_t s = 0;
  for (size_t i = 0; i < times_ms.size(); ++i) {
    if (!valid[i] || !std::isfinite(width_px[i]) || !(width_px[i] > 0)) continue;
    const double t = times_ms[i];
    while (s < stretches.size() && stretches[s].offset_ms < t) ++s;
    const bool in_speech = s < stretches.size() && stretches[s].onset_ms <= t;
    if (!in_speech) silent.push_back(width_px[i]);
  }
  if (silent.empty()) {
    throw std::invalid_argument("no tracked frame lies in silence, so the neutral mouth width "
                                "MW0 is unknown (record silence before or after speaking)");
  }
  const size_t mid = silent.size() / 2;
  std::nth_element(silent.begin(), silent.begin() + static_cast<long>(mid), silent.end());
  double median = silent[mid];
  if (silent.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(silent.begin(), silent.begin() + static_cast<long>(mid)));
  }
  return median;
}

}  // namespace dvm::model
