#pragma once
// Mandarin pinyin → initial + final → viseme sequence with time splits.
//
//   auto s = dvm::model::ParsePinyin("zhuang1");
//   // s.initial == "zh", s.final_canonical == "uang", s.tone == 1,
//   // s.final_visemes == {{"u", 0.25}, {"a", 0.5}, {"g", 0.25}}
//
// Accepted spellings: tone digit 1–5 at the end (or none: neutral tone), ü written as
// `ü`, `v` or `u:`, the y/w spellings (yi, wu, yu, yuan …), j/q/x + u meaning ü, the
// contractions iu = iou, ui = uei, un = uen (ün after j q x y), the apical vowel of
// zhi chi shi ri zi ci si (viseme `ii`), and er. Every syllable of the standard syllable
// table parses; anything else (including erhua such as "huar") throws
// std::invalid_argument naming the syllable. The decomposition of compound and nasal
// finals into visemes is the table in mandarin_finals.cpp (see docs/mandarin.md).

#include <string>
#include <vector>

#include "model/timeline.h"

namespace dvm::model {

struct VisemePart {
  std::string viseme;
  double fraction = 1.0;  // share of the final's duration; the parts of a final sum to 1
};

struct PinyinSyllable {
  std::string written;          // as given
  std::string initial;          // "" for zero-initial syllables
  std::string final_written;    // the final as spelled after the initial ("ang", "ui")
  std::string final_canonical;  // the final in full form ("uei", "üan", "-i")
  int tone = 5;                 // 1..4, 5 = neutral
  std::vector<VisemePart> final_visemes;
};

PinyinSyllable ParsePinyin(const std::string& syllable);

// Splits a space-separated pinyin string ("ni3 hao3") and parses every syllable.
std::vector<PinyinSyllable> ParsePinyinList(const std::string& text);

// The viseme names of the inventory: initials, single-shape finals, "sil".
const std::vector<std::string>& InitialVisemes();
const std::vector<std::string>& FinalVisemes();  // a o e i u v er ii
bool IsKnownViseme(const std::string& name);     // initials, finals or sil

// Lays syllables out on a timeline: each syllable lasts syllable_ms, separated by
// pause_ms of silence, starting after lead_ms of silence. Inside a syllable the initial
// takes initial_fraction of the time and the final's visemes share the rest by their
// fractions.
struct SyllableTiming {
  double lead_ms = 200.0;
  double syllable_ms = 250.0;
  double pause_ms = 300.0;
  double tail_ms = 200.0;
  double initial_fraction = 0.3;
  bool IsValid(std::string* why) const;
};

Timeline LayOutSyllables(const std::vector<PinyinSyllable>& syllables,
                         const SyllableTiming& timing);

// Splits one syllable interval into its phones (initial first, then the final's visemes).
std::vector<Phone> SyllablePhones(const PinyinSyllable& syllable, double start_ms,
                                  double end_ms, double initial_fraction);
// Splits with an explicit initial/final boundary (from segmentation).
std::vector<Phone> SyllablePhonesSplit(const PinyinSyllable& syllable, double start_ms,
                                       double boundary_ms, double end_ms);

}  // namespace dvm::model
