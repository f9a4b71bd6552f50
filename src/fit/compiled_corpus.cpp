#include "fit/compiled_corpus.h"

#include <stdexcept>

#include "model/synthesis.h"

namespace dvm::fit {

CompiledCorpus::CompiledCorpus(const Corpus& corpus, const model::VisemeModel& model)
    : parameters_(corpus.parameters) {
  if (corpus.parameters != model.parameters) {
    throw std::invalid_argument("the corpus and the model have different mouth parameters");
  }
  recordings_.reserve(corpus.recordings.size());
  for (const Recording& r : corpus.recordings) {
    CompiledRecording c;
    c.name = r.name;
    try {
      model::CompiledUtterance u = model::CompileUtterance(model, r.timeline);
      c.layout = std::make_shared<const model::UtteranceLayout>(std::move(u.layout));
      c.slot_visemes = std::move(u.slot_visemes);
    } catch (const std::invalid_argument&) {
      std::throw_with_nested(std::invalid_argument("recording " + r.name));
    }
    c.times_ms.resize(parameters_.size());
    c.values_mw.resize(parameters_.size());
    for (size_t p = 0; p < parameters_.size(); ++p) {
      for (size_t i = 0; i < r.times_ms.size(); ++i) {
        if (!r.ValidAt(p, i)) continue;
        c.times_ms[p].push_back(r.times_ms[i]);
        c.values_mw[p].push_back(r.values_mw[p][i]);
      }
    }
    c.speech_phones = model::SpeechPhones(r.timeline);
    c.only_finals = HasOnlyFinals(r);
    recordings_.push_back(std::move(c));
  }
}

long CompiledCorpus::FrameCount() const {
  long count = 0;
  for (const CompiledRecording& r : recordings_) {
    for (const auto& t : r.times_ms) count += static_cast<long>(t.size());
  }
  return count;
}

}  // namespace dvm::fit
