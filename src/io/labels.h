#pragma once
// Label files: Praat TextGrid (long text format, tiers `syllables` and `phones`) and
// Audacity label tracks (start_s<TAB>end_s<TAB>label, seconds), chosen by extension
// (.TextGrid; .txt or .tsv). Times in the model's Timeline are ms.
//
//   dvm::model::Timeline t = dvm::io::ReadLabels("take1.TextGrid");
//   dvm::io::WriteLabels("take1.txt", t);   // atomic
//
// Readers throw std::invalid_argument naming the file and line of malformed input, and
// std::runtime_error when the file cannot be read.

#include <string>

#include "model/timeline.h"

namespace dvm::io {

enum class LabelFormat { kTextGrid, kAudacity };

// By extension: .TextGrid (any case) → TextGrid; .txt, .tsv → Audacity. Throws
// std::invalid_argument for anything else.
LabelFormat LabelFormatForPath(const std::string& path);

model::Timeline ReadLabels(const std::string& path);
void WriteLabels(const std::string& path, const model::Timeline& timeline);

// TextGrid: reads the interval tiers named `phones` and `syllables` (either may be
// missing, not both); other tiers are ignored. Empty intervals in `phones` are silence.
model::Timeline ParseTextGrid(const std::string& text, const std::string& source_name);
// Writes both tiers covering [xmin, xmax] (gaps filled with "sil" / ""), long text format.
std::string FormatTextGrid(const model::Timeline& timeline);

// Audacity: one label per line. Labels that are viseme names of the inventory (or sil)
// become phones; anything else is taken as a syllable (pinyin). Point labels (start ==
// end) are rejected.
model::Timeline ParseAudacityLabels(const std::string& text, const std::string& source_name);
// Writes the phones (silence included), then nothing else: Audacity shows one track per
// file. Use WriteAudacitySyllables for the syllable track.
std::string FormatAudacityLabels(const model::Timeline& timeline);
std::string FormatAudacitySyllables(const model::Timeline& timeline);

}  // namespace dvm::io
