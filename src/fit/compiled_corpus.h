#pragma once
// A corpus prepared once for many solves: per recording its blend layout (phones by viseme
// slot, speech stretches) and, per mouth parameter, the valid frames only.
//
//   dvm::fit::CompiledCorpus compiled(corpus, start_model);
//   const auto& r = compiled.recordings()[0];
//   // r.slot_visemes[k] is the viseme of slot k; r.times_ms[p], r.values_mw[p] the valid
//   // frames of parameter p.

#include <memory>
#include <string>
#include <vector>

#include "fit/recording.h"
#include "model/blend.h"
#include "model/timeline.h"
#include "model/viseme_model.h"

namespace dvm::fit {

struct CompiledRecording {
  std::string name;
  std::shared_ptr<const model::UtteranceLayout> layout;
  std::vector<std::string> slot_visemes;
  std::vector<model::Phone> speech_phones;     // for per-viseme scores
  std::vector<std::vector<double>> times_ms;   // [parameter][valid frame]
  std::vector<std::vector<double>> values_mw;  // [parameter][valid frame]
  bool only_finals = false;                    // HasOnlyFinals
};

class CompiledCorpus {
 public:
  // The model supplies the viseme inventory and the parameter order (which must be the
  // corpus's). Throws std::invalid_argument naming the recording whose phones name a
  // viseme the model lacks, or when the parameters differ.
  CompiledCorpus(const Corpus& corpus, const model::VisemeModel& model);

  const std::vector<CompiledRecording>& recordings() const { return recordings_; }
  const std::vector<std::string>& parameters() const { return parameters_; }
  long FrameCount() const;  // valid (frame, parameter) pairs over the whole corpus

 private:
  std::vector<std::string> parameters_;
  std::vector<CompiledRecording> recordings_;
};

}  // namespace dvm::fit
