#pragma once
// What the fitter learns from: per recording, the tracked mouth parameters in MW0 units
// at the frame times and the phone timeline, both on one clock (ms).
//
//   dvm::io::Track track = dvm::io::ReadTrack("take1.track.csv");       // px
//   dvm::model::Timeline labels = dvm::io::ReadLabels("take1.TextGrid");
//   dvm::fit::Recording r = dvm::fit::MakeRecording("take1", track, labels,
//                                                   dvm::model::DefaultParameters());
//   // r.values_mw[p][i]: parameter p at r.times_ms[i], divided by r.mw0_px.
//
// A frame is valid when its status is ok and its value is a finite number; invalid
// frames carry no weight (SPEC §2).

#include <string>
#include <vector>

#include "io/curve_csv.h"
#include "model/timeline.h"

namespace dvm::fit {

struct Recording {
  std::string name;
  model::Timeline timeline;
  std::vector<double> times_ms;                // non-decreasing
  std::vector<std::vector<double>> values_mw;  // [parameter][frame], Corpus::parameters order
  std::vector<bool> valid;                     // by frame
  double mw0_px = 1.0;                         // the neutral mouth width it was divided by

  bool ValidAt(size_t parameter, size_t frame) const;
  long ValidCount() const;  // over all parameters and frames
};

struct Corpus {
  std::vector<std::string> parameters;
  std::vector<Recording> recordings;
};

// Normalises a track (px) to MW0 (model::NeutralMouthWidthPx over the silent frames of the
// timeline) and keeps the parameters named, in that order. Throws std::invalid_argument
// when the track lacks one of them (or `width`), its frames are not in time order, no
// frame is valid, or no valid frame lies in silence.
Recording MakeRecording(const std::string& name, const io::Track& track,
                        const model::Timeline& timeline,
                        const std::vector<std::string>& parameters);

// True when every speech phone is a single-shape final (a o e i u v er ii): the
// recordings of stage 1 (SPEC §2). False when the recording has no speech at all.
bool HasOnlyFinals(const Recording& recording);

// The distinct visemes of the speech phones, in first-use order.
std::vector<std::string> RecordingVisemes(const Recording& recording);

}  // namespace dvm::fit
