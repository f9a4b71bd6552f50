#pragma once
// The whole `dvm segment` pipeline as one call: read a recording's audio, find its
// syllables and initial/final cuts, and lay them out as a label timeline.
//
//   dvm::audio::SegmentOptions options;
//   options.transcript = "ba1 ma1";                       // optional
//   auto r = dvm::audio::SegmentRecording("take1.mp4", options);
//   dvm::io::WriteLabels("take1.TextGrid", r.timeline);
//   dvm::audio::WriteFeatureCsv("take1.features.csv", r.segmentation);
//
// The timeline (times on the recording's clock, ms):
// - syllables: one per syllable, labelled with its pinyin, or `syl` without a transcript;
// - phones: `sil` from the start of the recording to the first syllable, between
//   syllables and after the last. Inside a syllable, with a transcript: the initial as
//   its viseme name (none for a zero-initial syllable), then the final's visemes sharing
//   the final by their fractions (model::SyllablePhonesSplit). Without a transcript the
//   visemes are unknown; UnknownPhones says what to write instead:
//   kInitialFinal (for TextGrids): the labels `initial` and `final`, deliberately not
//     viseme names, so the cut is visible in Praat but the file cannot be mistaken for
//     phone labels by the trainer;
//   kOmit (for Audacity files, where every label that is not a viseme name is read back
//     as a syllable): only the `sil` phones, so the file reads back as syllables + pauses.
//
// For plots (`dvm plot`): RecordingSegmentation has the waveform (clip.samples at
// clip.sample_rate_hz from clip.start_ms), the feature tracks
// (segmentation.features.track: log energy in dB and ZCR per second at FrameTimeMs(k);
// .fine the same at ~1 ms), the thresholds (segmentation.upper/lower_threshold_db,
// noise_floor_db) and the cuts (segmentation.syllables: start, initial/final boundary,
// end, peak). WaveformEnvelope reduces the waveform to min/max columns for drawing.

#include <string>
#include <vector>

#include "audio/audio_source.h"
#include "audio/energy_segmenter.h"
#include "model/pinyin.h"
#include "model/timeline.h"

namespace dvm::audio {

inline constexpr const char* kUnknownSyllable = "syl";
inline constexpr const char* kInitialLabel = "initial";
inline constexpr const char* kFinalLabel = "final";

enum class UnknownPhones { kInitialFinal, kOmit };

// Lays the cuts out as above. transcript is empty (no transcript) or has one syllable per
// cut (else std::invalid_argument). The recording spans [start_ms, end_ms].
model::Timeline SegmentationTimeline(const std::vector<SyllableCut>& cuts,
                                     const std::vector<model::PinyinSyllable>& transcript,
                                     double start_ms, double end_ms, UnknownPhones unknown);

struct SegmentOptions {
  SegmenterOptions segmenter;
  std::string transcript;  // space-separated pinyin with tone digits; empty = none
  UnknownPhones unknown_phones = UnknownPhones::kInitialFinal;
};

struct RecordingSegmentation {
  AudioClip clip;
  std::vector<model::PinyinSyllable> transcript;  // parsed; empty without one
  Segmentation segmentation;
  model::Timeline timeline;
};

// Errors name the file: see audio_source.h and energy_segmenter.h; a bad transcript
// syllable throws std::invalid_argument naming it.
RecordingSegmentation SegmentRecording(const std::string& path, const SegmentOptions& options);

// One row per coarse frame: time_ms,log_energy,zcr,syllable (1 inside a cut syllable).
std::string FormatSegmentationFeatures(const Segmentation& segmentation);
// Atomic: the file is written whole or not at all.
void WriteFeatureCsv(const std::string& path, const Segmentation& segmentation);

struct WaveformEnvelope {
  double start_ms = 0.0;
  double column_ms = 0.0;
  std::vector<float> min;  // per column
  std::vector<float> max;
};
// `columns` (>= 1) equal slices of the clip, each with its smallest and largest sample.
WaveformEnvelope MakeWaveformEnvelope(const AudioClip& clip, size_t columns);

}  // namespace dvm::audio
