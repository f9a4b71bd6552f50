#pragma once
// Measured curves for plots, from a track CSV (px, normalised to MW0) or a curve CSV
// (already in MW0).

#include <string>
#include <vector>

#include "io/curve_csv.h"
#include "model/timeline.h"
#include "plot/utterance_plot.h"

namespace dvm::plot {

// mw0_px <= 0: MW0 from the track's silent frames (model/normalisation.h). Lost frames
// become gaps.
std::vector<MeasuredCurve> MeasuredFromTrack(const io::Track& track,
                                             const model::Timeline& timeline, double mw0_px,
                                             const std::string& label);
std::vector<MeasuredCurve> MeasuredFromCurves(const model::Curves& curves,
                                              const std::string& label);

}  // namespace dvm::plot
