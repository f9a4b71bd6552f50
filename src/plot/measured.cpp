#include "plot/measured.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/normalisation.h"

namespace dvm::plot {

std::vector<MeasuredCurve> MeasuredFromTrack(const io::Track& track,
                                             const model::Timeline& timeline, double mw0_px,
                                             const std::string& label) {
  std::vector<double> times;
  std::vector<bool> valid;
  for (const auto& f : track.frames) {
    times.push_back(f.time_ms);
    valid.push_back(f.ok);
  }
  if (!(mw0_px > 0)) {
    const auto it = std::find(track.parameters.begin(), track.parameters.end(), "width");
    if (it == track.parameters.end()) {
      throw std::invalid_argument("the track has no width column, so MW0 is unknown; give it");
    }
    const size_t w = static_cast<size_t>(it - track.parameters.begin());
    std::vector<double> widths;
    for (const auto& f : track.frames) widths.push_back(f.values[w]);
    mw0_px = model::NeutralMouthWidthPx(times, widths, valid, timeline);
  }
  std::vector<MeasuredCurve> out;
  for (size_t p = 0; p < track.parameters.size(); ++p) {
    MeasuredCurve curve;
    curve.parameter = track.parameters[p];
    curve.label = label;
    curve.times_ms = times;
    for (const auto& f : track.frames) {
      curve.values_mw.push_back(f.ok ? f.values[p] / mw0_px : NAN);
    }
    out.push_back(std::move(curve));
  }
  return out;
}

std::vector<MeasuredCurve> MeasuredFromCurves(const model::Curves& curves,
                                              const std::string& label) {
  std::vector<MeasuredCurve> out;
  for (size_t p = 0; p < curves.parameters.size(); ++p) {
    out.push_back({curves.parameters[p], curves.times_ms, curves.values[p], label});
  }
  return out;
}

}  // namespace dvm::plot
