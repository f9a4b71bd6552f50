#pragma once
// Ready TRACK.csv|LABELS corpora made in code: the reference model's curves along pinyin
// timelines (model::LayOutSyllables with per-recording durations), sampled at 25 fps and
// written as a pixel track with a known MW0, with the labels as a TextGrid and a
// manifest naming the pairs.

#include <string>
#include <vector>

#include "model/viseme_model.h"

namespace dvm::pipeline::testing {

struct PairCorpus {
  std::string manifest_path;
  std::string manifest_text;
  std::vector<std::string> names;
};

// One recording per line of `lines` into `dir`; `seed` varies the durations.
PairCorpus WritePairCorpus(const model::VisemeModel& reference, const std::vector<std::string>& lines,
                           const std::string& dir, unsigned seed, double mw0_px = 90.0);

// samples/corpus/reference_model.json.
model::VisemeModel SampleReferenceModel();

}  // namespace dvm::pipeline::testing
