#pragma once
// A phone timeline: what is said and when, on the recording's clock (ms).
//
//   dvm::model::Timeline timeline;
//   timeline.phones = {{100.0, 180.0, "b"}, {180.0, 400.0, "a"}};
//   auto stretches = dvm::model::SpeechStretches(timeline);  // one stretch, 100..400 ms
//
// `sil` (or an empty label) marks silence. Phones are sorted by start and do not overlap.

#include <string>
#include <vector>

namespace dvm::model {

inline constexpr const char* kSilence = "sil";

struct Phone {
  double start_ms = 0.0;
  double end_ms = 0.0;
  std::string viseme;  // a viseme name of the inventory, or "sil"
};

struct Syllable {
  double start_ms = 0.0;
  double end_ms = 0.0;
  std::string pinyin;  // as written, e.g. "zhuang1"; may be empty when unknown
};

struct Timeline {
  std::vector<Syllable> syllables;  // optional
  std::vector<Phone> phones;        // silence phones may be present or left as gaps
};

// A maximal run of touching non-silence phones: from the onset of the first to the offset
// of the last. Two phones touch when the second starts within kTouchToleranceMs of the
// first's end; any gap or `sil` phone between them is a pause.
struct SpeechStretch {
  double onset_ms = 0.0;
  double offset_ms = 0.0;
};

inline constexpr double kTouchToleranceMs = 1e-6;

bool IsSilence(const std::string& viseme);

// Checks order, non-negative durations and no overlap; throws std::invalid_argument naming
// the offending phone.
void ValidateTimeline(const Timeline& timeline);

// The non-silence phones, in time order.
std::vector<Phone> SpeechPhones(const Timeline& timeline);

std::vector<SpeechStretch> SpeechStretches(const Timeline& timeline);

// First start and last end over all phones (and syllables); {0, 0} when empty.
double TimelineStartMs(const Timeline& timeline);
double TimelineEndMs(const Timeline& timeline);

}  // namespace dvm::model
