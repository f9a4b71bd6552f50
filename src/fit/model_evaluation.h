#pragma once
// How well a model's curves follow tracked ones (SPEC §2 loss, in MW0 units): RMSE and
// Pearson correlation per recording and mouth parameter, over valid frames only.
//
//   dvm::fit::CompiledCorpus compiled(corpus, model);
//   dvm::fit::EvaluationReport r = dvm::fit::EvaluateModel(model, compiled);
//   r.recordings[0].parameters[1].rmse_mw;   // `opening` of the first recording

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "fit/compiled_corpus.h"
#include "model/viseme_model.h"

namespace dvm::fit {

struct ParameterScore {
  long frames = 0;
  double rmse_mw = std::numeric_limits<double>::quiet_NaN();
  // NaN when either curve is constant over the frames (or there are fewer than 2).
  double correlation = std::numeric_limits<double>::quiet_NaN();
};

struct RecordingScore {
  std::string name;
  std::vector<ParameterScore> parameters;  // model parameter order
  ParameterScore all;                      // pooled over the parameters (rmse only)
};

struct EvaluationReport {
  std::vector<std::string> parameters;
  std::vector<RecordingScore> recordings;
  std::vector<ParameterScore> totals;  // per parameter, pooled over the recordings
  ParameterScore all;                  // everything pooled (rmse only)
};

// The model's parameters must be the corpus's, and it must hold every viseme used.
EvaluationReport EvaluateModel(const model::VisemeModel& model, const CompiledCorpus& corpus);

struct SquaredError {
  double sum = 0.0;
  long count = 0;
  double Rmse() const;  // NaN when count is 0
};

// Σ (F − y)² over every valid frame and parameter of the chosen recordings (indices into
// corpus.recordings()).
SquaredError ModelSquaredError(const model::VisemeModel& model, const CompiledCorpus& corpus,
                               const std::vector<size_t>& recordings);

// Per viseme: the RMSE over every parameter of the frames that lie within one of its phones.
std::map<std::string, double> VisemeRmse(const model::VisemeModel& model,
                                         const CompiledCorpus& corpus);

// The model's curve of parameter p at the valid frames of a recording.
std::vector<double> ModelCurve(const model::VisemeModel& model, const CompiledRecording& recording,
                               size_t parameter);

}  // namespace dvm::fit
