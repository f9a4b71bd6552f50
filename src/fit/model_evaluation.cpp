#include "fit/model_evaluation.h"

#include <cmath>

#include "model/curve_blender.h"
#include "model/synthesis.h"

namespace dvm::fit {
namespace {

// Running sums for RMSE and Pearson correlation.
struct Moments {
  long n = 0;
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, sq = 0;

  void Add(double model, double observed) {
    ++n;
    sx += model;
    sy += observed;
    sxx += model * model;
    syy += observed * observed;
    sxy += model * observed;
    sq += (model - observed) * (model - observed);
  }
  void Merge(const Moments& o) {
    n += o.n;
    sx += o.sx;
    sy += o.sy;
    sxx += o.sxx;
    syy += o.syy;
    sxy += o.sxy;
    sq += o.sq;
  }
  ParameterScore Score(bool with_correlation) const {
    ParameterScore s;
    s.frames = n;
    if (n == 0) return s;
    const auto count = static_cast<double>(n);
    s.rmse_mw = std::sqrt(sq / count);
    if (with_correlation && n >= 2) {
      const double vx = sxx - sx * sx / count;
      const double vy = syy - sy * sy / count;
      if (vx > 0.0 && vy > 0.0) s.correlation = (sxy - sx * sy / count) / std::sqrt(vx * vy);
    }
    return s;
  }
};

}  // namespace

double SquaredError::Rmse() const {
  return count == 0 ? std::numeric_limits<double>::quiet_NaN()
                    : std::sqrt(sum / static_cast<double>(count));
}

std::vector<double> ModelCurve(const model::VisemeModel& model, const CompiledRecording& recording,
                               size_t parameter) {
  const model::ParameterTerms<double> terms =
      model::TermsForParameter(model, recording.slot_visemes, model.parameters.at(parameter));
  std::vector<double> curve;
  model::BlendCurve(*recording.layout, terms, recording.times_ms[parameter], &curve);
  return curve;
}

EvaluationReport EvaluateModel(const model::VisemeModel& model, const CompiledCorpus& corpus) {
  EvaluationReport report;
  report.parameters = corpus.parameters();
  const size_t n = report.parameters.size();
  std::vector<Moments> totals(n);
  Moments all;
  for (const CompiledRecording& r : corpus.recordings()) {
    RecordingScore score;
    score.name = r.name;
    Moments pooled;
    for (size_t p = 0; p < n; ++p) {
      const std::vector<double> curve = ModelCurve(model, r, p);
      Moments m;
      for (size_t i = 0; i < curve.size(); ++i) m.Add(curve[i], r.values_mw[p][i]);
      score.parameters.push_back(m.Score(true));
      pooled.Merge(m);
      totals[p].Merge(m);
    }
    score.all = pooled.Score(false);
    all.Merge(pooled);
    report.recordings.push_back(std::move(score));
  }
  for (const Moments& m : totals) report.totals.push_back(m.Score(true));
  report.all = all.Score(false);
  return report;
}

SquaredError ModelSquaredError(const model::VisemeModel& model, const CompiledCorpus& corpus,
                               const std::vector<size_t>& recordings) {
  SquaredError e;
  for (size_t index : recordings) {
    const CompiledRecording& r = corpus.recordings().at(index);
    for (size_t p = 0; p < corpus.parameters().size(); ++p) {
      const std::vector<double> curve = ModelCurve(model, r, p);
      for (size_t i = 0; i < curve.size(); ++i) {
        const double d = curve[i] - r.values_mw[p][i];
        e.sum += d * d;
      }
      e.count += static_cast<long>(curve.size());
    }
  }
  return e;
}

std::map<std::string, double> VisemeRmse(const model::VisemeModel& model,
                                         const CompiledCorpus& corpus) {
  std::map<std::string, SquaredError> errors;
  for (const CompiledRecording& r : corpus.recordings()) {
    for (size_t p = 0; p < corpus.parameters().size(); ++p) {
      const std::vector<double> curve = ModelCurve(model, r, p);
      const std::vector<double>& times = r.times_ms[p];
      size_t phone = 0;
      for (size_t i = 0; i < curve.size(); ++i) {
        while (phone < r.speech_phones.size() && r.speech_phones[phone].end_ms < times[i]) ++phone;
        if (phone == r.speech_phones.size()) break;
        const model::Phone& ph = r.speech_phones[phone];
        if (times[i] < ph.start_ms) continue;
        const double d = curve[i] - r.values_mw[p][i];
        SquaredError& e = errors[ph.viseme];
        e.sum += d * d;
        ++e.count;
      }
    }
  }
  std::map<std::string, double> rmse;
  for (const auto& [viseme, e] : errors) rmse[viseme] = e.Rmse();
  return rmse;
}

}  // namespace dvm::fit
