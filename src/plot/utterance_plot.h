#pragma once
// The paper's figures (fig. 1, 2, 4): the share of every dominance term over time on
// top, the blended parameter curve below with the phone labels on the time axis, and a
// measured curve dotted over it when given.
//
//   auto figure = dvm::plot::PlotUtterance(model, timeline, {}, &measured);
//   figure.WritePng("ba.png");

#include <string>
#include <vector>

#include "model/timeline.h"
#include "model/viseme_model.h"
#include "plot/figure.h"

namespace dvm::plot {

struct UtterancePlotOptions {
  std::vector<std::string> parameters = {"opening"};  // one pair of panels each
  int width_px = 1200;
  int height_px = 0;       // 0: 360 px per parameter
  double step_ms = 2.0;
  std::string title;
};

struct MeasuredCurve {
  std::string parameter;
  std::vector<double> times_ms;
  std::vector<double> values_mw;  // NaN where the tracker lost the mouth
  std::string label = "measured";
};

Figure PlotUtterance(const model::VisemeModel& model, const model::Timeline& timeline,
                     const UtterancePlotOptions& options,
                     const std::vector<MeasuredCurve>& measured = {});

}  // namespace dvm::plot
