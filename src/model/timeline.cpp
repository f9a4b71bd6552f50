#include "model/timeline.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dvm::model {

bool IsSilence(const std::string& viseme) { return viseme.empty() || viseme == kSilence; }

void ValidateTimeline(const Timeline& timeline) {
  const auto& phones = timeline.phones;
  for (size_t i = 0; i < phones.size(); ++i) {
    const Phone& p = phones[i];
    const std::string where = "phone " + std::to_string(i + 1) + " ('" + p.viseme + "')";
    if (!std::isfinite(p.start_ms) || !std::isfinite(p.end_ms)) {
      throw std::invalid_argument(where + ": time is not a finite number");
    }
    if (p.end_ms < p.start_ms) {
      throw std::invalid_argument(where + ": ends before it starts");
    }
    if (i > 0 && p.start_ms < phones[i - 1].end_ms - kTouchToleranceMs) {
      throw std::invalid_argument(where + ": overlaps the phone before it");
    }
  }
}

std::vector<Phone> SpeechPhones(const Timeline& timeline) {
  std::vector<Phone> speech;
  for (const Phone& p : timeline.phones) {
    if (!IsSilence(p.viseme)) speech.push_back(p);
  }
  return speech;
}

std::vector<SpeechStretch> SpeechStretches(const Timeline& timeline) {
  std::vector<SpeechStretch> stretches;
  bool open = false;
  for (const Phone& p : timeline.phones) {
    if (IsSilence(p.viseme)) {
      if (p.end_ms - p.start_ms > kTouchToleranceMs) open = false;
      continue;
    }
    if (open && p.start_ms - stretches.back().offset_ms <= kTouchToleranceMs) {
      stretches.back().offset_ms = std::max(stretches.back().offset_ms, p.end_ms);
    } else {
      stretches.push_back({p.start_ms, p.end_ms});
    }
    open = true;
  }
  return stretches;
}

double TimelineStartMs(const Timeline& timeline) {
  double start = INFINITY;
  for (const Phone& p : timeline.phones) start = std::min(start, p.start_ms);
  for (const Syllable& s : timeline.syllables) start = std::min(start, s.start_ms);
  return std::isfinite(start) ? start : 0.0;
}

double TimelineEndMs(const Timeline& timeline) {
  double end = -INFINITY;
  for (const Phone& p : timeline.phones) end = std::max(end, p.end_ms);
  for (const Syllable& s : timeline.syllables) end = std::max(end, s.end_ms);
  return std::isfinite(end) ? end : 0.0;
}

}  // namespace dvm::model
