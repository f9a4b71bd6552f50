#pragma once
// The data behind pinyin parsing: the legal syllables of standard Mandarin and the
// decomposition of every final into visemes with time shares. See docs/mandarin.md for
// where each choice comes from.

#include <string>
#include <vector>

#include "model/pinyin.h"

namespace dvm::model::mandarin {

// Finals in canonical full form ("uei", "üan", "-i" for the apical vowel), each as a
// sequence of visemes whose fractions sum to 1.
struct FinalDecomposition {
  const char* canonical;
  std::vector<VisemePart> parts;
};
const std::vector<FinalDecomposition>& FinalTable();

// Every legal syllable without tone, written as in standard pinyin with ü as "v"
// (lv, nve, yu, ju …): 400-odd entries.
const std::vector<std::string>& LegalSyllables();

}  // namespace dvm::model::mandarin
