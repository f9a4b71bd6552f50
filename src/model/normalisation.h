#pragma once
// MW0, the speaker's neutral mouth width (SPEC §1): the median `width` over the valid
// frames that fall in silence (outside every speech stretch of the timeline). Models work
// in MW0 units so that recordings of any resolution agree.
//
//   double mw0_px = dvm::model::NeutralMouthWidthPx(times_ms, width_px, valid, timeline);
//   for (double& v : opening_px) v /= mw0_px;

#include <vector>

#include "model/timeline.h"

namespace dvm::model {

// Throws std::invalid_argument when no valid frame lies in silence (then MW0 is unknown:
// the recording needs silence before or after the speech).
double NeutralMouthWidthPx(const std::vector<double>& times_ms,
                           const std::vector<double>& width_px, const std::vector<bool>& valid,
                           const Timeline& timeline);

}  // namespace dvm::model
