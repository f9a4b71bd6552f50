#include "model/utterance_input.h"

#include <cmath>
#include <stdexcept>

#include "model/synthesis.h"

namespace dvm::model {

bool TimeGrid::IsValid(std::string* why) const {
  if (!(step_ms > 0.0) || !std::isfinite(step_ms)) {
    if (why) *why = "the time step must be a positive number of ms";
    return false;
  }
  return true;
}

std::vector<double> TimesForTimeline(const Timeline& timeline, const TimeGrid& grid) {
  std::string why;
  if (!grid.IsValid(&why)) throw std::invalid_argument(why);
  if (timeline.phones.empty() && timeline.syllables.empty()) {
    throw std::invalid_argument("the timeline has no labels");
  }
  return RegularTimes(TimelineStartMs(timeline), TimelineEndMs(timeline), grid.step_ms);
}

}  // namespace dvm::model
