#include "plot/utterance_plot.h"

#include <algorithm>
#include <stdexcept>

#include "model/synthesis.h"

namespace dvm::plot {

Figure PlotUtterance(const model::VisemeModel& model, const model::Timeline& timeline,
                     const UtterancePlotOptions& options,
                     const std::vector<MeasuredCurve>& measured) {
  if (options.parameters.empty()) throw std::invalid_argument("no parameter to plot");
  for (const auto& p : options.parameters) {
    if (model.ParameterIndex(p) < 0) {
      throw std::invalid_argument("the model has no parameter '" + p + "'");
    }
  }
  double start = model::TimelineStartMs(timeline), end = model::TimelineEndMs(timeline);
  for (const auto& m : measured) {
    if (!m.times_ms.empty()) {
      start = std::min(start, m.times_ms.front());
      end = std::max(end, m.times_ms.back());
    }
  }
  const auto times = model::RegularTimes(start, end, options.step_ms);
  const int height = options.height_px > 0 ? options.height_px
                                           : 360 * static_cast<int>(options.parameters.size());
  Figure figure(options.width_px, height, options.title);
  figure.SetTimeRange(start, end);

  std::vector<Mark> marks;
  for (const auto& p : timeline.phones) {
    marks.push_back({p.start_ms, model::IsSilence(p.viseme) ? "" : p.viseme});
    marks.push_back({p.end_ms, ""});
  }
  std::sort(marks.begin(), marks.end(), [](const Mark& a, const Mark& b) {
    return a.x < b.x || (a.x == b.x && a.label.size() > b.label.size());
  });
  marks.erase(std::unique(marks.begin(), marks.end(),
                          [](const Mark& a, const Mark& b) { return a.x == b.x; }),
              marks.end());

  const auto curves = model::Synthesize(model, timeline, times);
  for (const std::string& parameter : options.parameters) {
    Panel& top = figure.AddPanel("dominance share: " + parameter, 0.8);
    top.SetYRange(0.0, 1.0);
    const auto traces = model::TraceDominance(model, timeline, parameter, times);
    int colour = 0;
    for (const auto& trace : traces) {
      const bool silence = trace.id.kind != model::TermKind::kPhone;
      top.AddLine(times, trace.share, silence ? Colour{150, 150, 150} : Colour::ForIndex(colour++),
                  silence ? Stroke::kDashed : Stroke::kSolid, silence ? "" : trace.label);
    }
    top.SetMarks(marks);

    Panel& bottom = figure.AddPanel(
        parameter + " (MW0): model solid" + (measured.empty() ? "" : ", measured dotted"), 1.0);
    const auto& values = curves.values[static_cast<size_t>(model.ParameterIndex(parameter))];
    bottom.AddLine(times, values, {20, 20, 20}, Stroke::kSolid);
    for (const auto& m : measured) {
      if (m.parameter == parameter) {
        bottom.AddLine(m.times_ms, m.values_mw, {214, 39, 40}, Stroke::kDots, "");
      }
    }
    bottom.SetMarks(marks);
  }
  return figure;
}

}  // namespace dvm::plot
