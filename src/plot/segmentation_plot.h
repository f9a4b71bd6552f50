#pragma once
// The segmenter's evidence for a person to check: the waveform, the short-time log energy
// with the noise floor and the two thresholds, the zero-crossing rate, and the cuts
// (syllable starts and ends, initial/final boundaries) with the labels laid out from them.
//
//   auto r = dvm::audio::SegmentRecording("take1.wav", {});
//   dvm::plot::PlotSegmentation(r, {}).WritePng("take1.segments.png");

#include "audio/segment_recording.h"
#include "plot/figure.h"

namespace dvm::plot {

struct SegmentationPlotOptions {
  int width_px = 1400;
  int height_px = 800;
  std::string title;
};

Figure PlotSegmentation(const audio::RecordingSegmentation& recording,
                        const SegmentationPlotOptions& options);

}  // namespace dvm::plot
