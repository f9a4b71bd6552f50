#pragma once
// Where a transcript asks for more syllables than the pauses show: cuts runs of
// continuous speech into syllables (used by EnergySegmenter::Segment with a transcript).
//
//   dvm::audio::SplitterOptions options;
//   auto contours = dvm::audio::ComputeSplitContours(clip, features.fine, options);
//   auto spans = dvm::audio::SplitSpans(contours, runs, 20, options);  // 20 syllables
//
// Boundary evidence, per fine tick (≈1 ms):
// - energy: the fine track's power averaged over ±smoothing_ms, in dB. A syllable
//   boundary is an energy valley (a stop closure, a nasal or liquid between vowels);
//   its depth is how far the contour lies below the lower of the two maxima within
//   valley_reach_ms either side.
// - spectral change: band-energy flux, the RMS change (dB) of the spectrum's shape (five
//   octave bands, 250 Hz to 4 kHz, each band's level minus their mean) between
//   flux_lag_ms before and after the tick. Glides and formant jumps (zhong4|yao4) move
//   the spectrum where the energy has no valley.
// - unvoiced stretches: zero-crossing rate ≥ unvoiced_zcr_per_s for unvoiced_min_ms, or
//   a spectral tilt (top band minus bottom band) frication_tilt_db above the vowels'
//   median tilt and frication_above_floor_db above the recording's floor (weak
//   fricatives stay inside the zero-crossing dead band; noise tilts up but is quiet).
//   Mandarin syllables never end in a fricative, so a cut inside one goes to where it
//   starts (the s, sh, x, f, h … belongs to the syllable after it); the stretch counts
//   as one valley, as deep as its quietest tick.
// Candidate cuts are the ticks that are the lowest energy or the largest flux within
// ±candidate_spacing_ms (not inside an unvoiced stretch, nor within after_unvoiced_ms
// after one), and the starts of unvoiced stretches. Voicing goes on into a fricative, so
// the zero-crossing rate rises late: a chosen cut at an unvoiced stretch's start moves
// back to where the spectral tilt (top band minus bottom band) has made
// frication_onset_fraction of its climb from the vowel's, when it climbs by
// frication_min_rise_db within frication_lookback_ms.
//
// The cuts are chosen together, by dynamic programming over the candidates of all runs
// (every run keeps at least one syllable, no syllable crosses a pause), maximising
//   Σ cuts  score(valley depth, flux)   (saturating, see SplitterOptions)
// + Σ syllables −duration_weight · z²/2,  z = ln(duration / mean) / duration_sigma
// − Σ syllables prominence_weight · max(0, min_prominence_db − prominence)
//               (+ loudness_weight per dB the peak lies too far below the run's
//                loudest, for syllables short of min_prominence_db)
// where mean is the speech time over the syllable count (the speaking rate of this
// recording) and prominence that of the syllable's best energy peak: how far a local
// maximum stands above the lowest energy on each side of it within the syllable (the
// smaller of the two drops). A syllable should hold its own energy peak, a real local
// maximum, not the top of a slope. Syllables longer than max(600 ms, 4 × mean) are
// not looked for, except as the whole of a run.

#include <cstddef>
#include <string>
#include <vector>

#include "audio/audio_source.h"
#include "audio/features.h"

namespace dvm::audio {

struct SplitterOptions {
  double smoothing_ms = 10.0;          // half-width of the energy and band averages
  double valley_reach_ms = 120.0;
  double flux_lag_ms = 20.0;
  double candidate_spacing_ms = 15.0;
  double min_valley_db = 0.5;          // shallower dips are no valley
  double unvoiced_zcr_per_s = 2500.0;
  double unvoiced_min_ms = 15.0;
  double after_unvoiced_ms = 40.0;     // no cut this soon after an unvoiced stretch
  double frication_tilt_db = 12.0;     // tilt above the vowels' that is frication too
  double frication_above_floor_db = 10.0;  // … when this far above the recording's floor
  // A cut at an unvoiced stretch moves back to the fricative's onset (see below).
  double frication_lookback_ms = 80.0;
  double frication_min_rise_db = 6.0;
  double frication_onset_fraction = 0.25;
  double min_syllable_ms = 60.0;
  // Score of a cut: valley_weight · (1 − e^(−depth / valley_scale_db)) +
  // flux_weight · (1 − e^(−flux / flux_scale_db)).
  double valley_weight = 2.0;
  double valley_scale_db = 4.0;
  double flux_weight = 1.0;
  double flux_scale_db = 4.0;
  double duration_sigma = 0.5;         // of ln(duration), around the recording's mean
  double duration_weight = 2.0;
  double min_prominence_db = 3.0;
  double prominence_weight = 0.5;      // per dB of prominence short of the minimum
  // A peak short of min_prominence_db that also lies further than loudness_range_db
  // below the run's loudest is a fading tail or an aspiration, hardly a syllable:
  // loudness_weight per dB beyond.
  double loudness_range_db = 12.0;
  double loudness_weight = 1.0;
  bool IsValid(std::string* why) const;
};

// A run of speech or a syllable as fine-track ticks [on, off], inclusive.
struct TickSpan {
  size_t on = 0;
  size_t off = 0;
};

struct SplitContours {
  double tick_ms = 1.0;
  std::vector<double> energy_db;  // smoothed fine-track energy
  std::vector<double> flux_db;    // band-energy flux
  std::vector<double> tilt_db;    // highest band's level minus the lowest's
  std::vector<bool> unvoiced;
};

// Contours on the ticks of `fine` (the 1 ms track of ComputeFeatures(clip)).
SplitContours ComputeSplitContours(const AudioClip& clip, const FeatureTrack& fine,
                                   const SplitterOptions& options);

// Cuts `runs` (in time order, not overlapping) into `count` syllables as described
// above; a run cut at tick c gives [on, c − 1] and [c, off]. Empty when impossible:
// count < runs.size(), or too little time for count syllables of min_syllable_ms.
std::vector<TickSpan> SplitSpans(const SplitContours& contours, const std::vector<TickSpan>& runs,
                                 size_t count, const SplitterOptions& options);

// The score above of a given split of `runs` into `syllables` (each inside one run);
// −∞ when a syllable lies outside every run or is shorter than min_syllable_ms.
double SplitScore(const SplitContours& contours, const std::vector<TickSpan>& runs,
                  const std::vector<TickSpan>& syllables, const SplitterOptions& options);

// The prominence above, in dB: 0 when the smoothed energy only rises or only falls.
double PeakProminenceDb(const SplitContours& contours, TickSpan syllable);

}  // namespace dvm::audio
