#pragma once
// Syllables and their initial/final cut from short-time energy and zero-crossing rate.
//
//   dvm::audio::EnergySegmenter segmenter;                      // default options
//   dvm::audio::Segmentation s = segmenter.Segment(clip);       // as many as it hears
//   auto pinyin = dvm::model::ParsePinyinList("ba1 ma1");
//   dvm::audio::Segmentation t = segmenter.Segment(clip, pinyin);  // exactly two
//
// How (in the manner of Rabiner & Sambur, 1975, in dB):
// 1. Noise floor: the noise_percentile of the frame energies (features.h).
// 2. Two thresholds above it, ITU = floor + upper_threshold_db and ITL = floor +
//    lower_threshold_db (never more than max_range_db below the loudest frame, so a
//    recording with digital silence still has sane thresholds). A syllable needs a frame
//    above ITU and extends both ways while the energy stays above ITL (hysteresis).
//    Candidates closer than min_pause_ms are joined; shorter than min_syllable_ms dropped.
// 3. Boundaries on the 1 ms track: the noise power (mean over the frames outside every
//    candidate) is subtracted, and the syllable runs while its energy stays within
//    boundary_drop_db of its own peak — the definition a clean recording gives — but never
//    below what the noise alone reaches (the 99.5th percentile of the noise-subtracted,
//    smoothed energy away from speech; at least detection_margin × the noise power).
//    The test runs on energy averaged over boundary_smoothing_ms and crosses dips shorter
//    than boundary_bridge_ms (creaky tails, fricatives flicker); the boundary itself is
//    the outermost millisecond whose own energy reaches the level.
// 4. Unvoiced initials (s, sh, x, c, f, h, q, ch …) that are weaker than that: the onset
//    moves back over a run of high zero-crossing rate (≥ zcr_threshold_per_s, above the
//    silence's own rate) of at least zcr_min_run_ms within zcr_lookback_ms.
// 5. Initial/final: the final is the voiced nucleus — the first stretch of nucleus_min_ms
//    whose energy is within nucleus_drop_db of the syllable's peak and whose zero-crossing
//    rate is below voiced_zcr_per_s. What comes before it is the initial; shorter than
//    min_initial_ms counts as none.
// With a transcript the count is forced: extra candidates are merged with their nearest
// neighbour (weak short blips dropped first), missing ones are made by cutting the runs
// of speech where energy valleys, spectral change and the syllable-duration prior agree
// best, each syllable holding its own energy peak (syllable_splitter.h). Too little time
// or too few energy peaks throws std::invalid_argument naming the file.
// A transcript syllable without an initial (a, e, ou, er, yi, wu …) gets none; a voiced
// initial (m, n, l), or one where no unvoiced stretch was found, ends where the
// smoothed energy first comes within sonorant_drop_db of the syllable's peak.
//
// Robust to a DC offset (removed before both features), to level (every threshold is
// relative to the recording's own noise floor and peaks) and to steady noise (subtracted).

#include <string>
#include <vector>

#include "audio/audio_source.h"
#include "audio/features.h"
#include "audio/syllable_splitter.h"
#include "model/pinyin.h"

namespace dvm::audio {

struct SegmenterOptions {
  FeatureOptions features;
  double upper_threshold_db = 7.0;  // ITU above the noise floor
  double lower_threshold_db = 3.0;   // ITL above the noise floor
  double max_range_db = 45.0;        // ITU at least peak − max_range_db
  double boundary_drop_db = 35.0;
  double detection_margin = 0.1;     // × noise power, on the noise-subtracted energy
  double boundary_smoothing_ms = 30.0;
  double boundary_bridge_ms = 20.0;
  double min_syllable_ms = 50.0;
  double min_pause_ms = 40.0;
  double zcr_lookback_ms = 250.0;
  double zcr_threshold_per_s = 2500.0;
  double zcr_min_run_ms = 15.0;
  double nucleus_drop_db = 12.0;
  double voiced_zcr_per_s = 2500.0;
  double nucleus_min_ms = 15.0;
  double min_initial_ms = 15.0;
  double sonorant_drop_db = 4.0;
  SplitterOptions splitter;          // with a transcript: cutting runs of speech
  bool IsValid(std::string* why) const;
};

struct SyllableCut {
  double start_ms = 0.0;
  double final_start_ms = 0.0;  // the initial/final boundary; == start_ms without initial
  double end_ms = 0.0;
  double peak_ms = 0.0;         // time of the syllable's energy peak
  double peak_db = 0.0;         // fine-track energy there
  bool has_initial() const { return final_start_ms > start_ms; }
};

struct Segmentation {
  Features features;
  std::vector<SyllableCut> syllables;
  // What the decisions were based on, for plots and reports.
  double noise_floor_db = 0.0;
  double noise_power_db = 0.0;  // mean noise power subtracted on the fine track
  double upper_threshold_db = 0.0;
  double lower_threshold_db = 0.0;
  size_t candidates = 0;        // syllables found before a transcript forced the count
  int merges = 0;
  int splits = 0;
};

class EnergySegmenter {
 public:
  // Throws std::invalid_argument when the options are invalid.
  explicit EnergySegmenter(SegmenterOptions options = {});

  Segmentation Segment(const AudioClip& clip) const;
  // Exactly transcript.size() syllables (at least one), or std::invalid_argument.
  Segmentation Segment(const AudioClip& clip,
                       const std::vector<model::PinyinSyllable>& transcript) const;

  const SegmenterOptions& options() const { return options_; }

 private:
  SegmenterOptions options_;
};

}  // namespace dvm::audio
