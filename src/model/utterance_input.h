#pragma once
// Where a timeline comes from on the command line: labels, or pinyin laid out with a
// fixed syllable duration and pause. Shared by synth, plot and render.

#include <string>

#include "model/pinyin.h"
#include "model/timeline.h"

namespace dvm::model {

struct TimeGrid {
  double step_ms = 10.0;
  bool IsValid(std::string* why) const;
};

// Sample times from the first label's start to the last label's end.
std::vector<double> TimesForTimeline(const Timeline& timeline, const TimeGrid& grid);

}  // namespace dvm::model
