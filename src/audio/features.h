#pragma once
// Short-time log energy and zero-crossing rate (the paper's two audio features).
//
//   dvm::audio::FeatureOptions options;            // 25 ms windows every 10 ms
//   dvm::audio::Features f = dvm::audio::ComputeFeatures(clip, options);
//   // f.track.log_energy_db[k], f.track.zcr_per_s[k] at f.track.FrameTimeMs(k)
//
// Both tracks are computed from 1 ms "ticks" (round(sample_rate / 1000) samples): per tick
// the sum and sum of squares of the samples and the number of zero crossings, so a window
// of any length costs the same and the fine 1 ms track used to place boundaries comes for
// free. Window and hop are therefore whole ticks (25 ms at 44.1 kHz is 25 ticks of 44
// samples = 24.94 ms); `window_ms` and `hop_ms` in the result are the exact values used.
//
// Energy: 10·log10 of the mean square after removing the window's own mean (so a DC
// offset does not count as energy), in dB re full scale (a full-scale square wave is
// 0 dB), floored at kEnergyFloorDb. Zero crossings: the recording's mean is removed and a
// one-pole high-pass (~20 Hz) follows any drifting offset; a crossing counts only when the
// signal swings from above +dead_band to below −dead_band or back (Schmitt trigger), so
// noise hovering near zero does not count. The dead band is dead_band_noise_factor times
// the noise RMS estimated from the recording (its quiet frames), at least min_dead_band
// and at most a quarter of the loudest frame's RMS.

#include <cstddef>
#include <string>
#include <vector>

#include "audio/audio_source.h"

namespace dvm::audio {

inline constexpr double kEnergyFloorDb = -120.0;

struct FeatureOptions {
  double window_ms = 25.0;
  double hop_ms = 10.0;
  double dead_band_noise_factor = 3.0;
  double min_dead_band = 1e-4;       // full scale = 1
  double noise_percentile = 10.0;    // of frame energies, for the noise RMS
  bool IsValid(std::string* why) const;
};

// One feature track: frame k covers a window centred at FrameTimeMs(k).
struct FeatureTrack {
  double first_frame_ms = 0.0;  // centre of frame 0, on the clip's clock
  double hop_ms = 0.0;
  double window_ms = 0.0;
  std::vector<double> log_energy_db;
  std::vector<double> zcr_per_s;  // crossings per second
  // Energy of the first difference x[i] − x[i−1] (+6 dB per octave): frication stands
  // out of low-frequency noise here. dB re full scale like log_energy_db.
  std::vector<double> diff_energy_db;

  size_t size() const { return log_energy_db.size(); }
  double FrameTimeMs(size_t k) const { return first_frame_ms + static_cast<double>(k) * hop_ms; }
  // The frame whose centre is nearest to time_ms, clamped to the track.
  size_t NearestFrame(double time_ms) const;
};

struct Features {
  FeatureTrack track;  // window_ms / hop_ms of the options
  // 10 ms windows every tick (≈1 ms): where boundaries are placed.
  FeatureTrack fine;
  double dead_band = 0.0;       // amplitude used for the crossings
  double noise_floor_db = 0.0;  // noise_percentile of track energies
};

inline constexpr double kFineWindowMs = 10.0;

// Throws std::invalid_argument for invalid options or an empty clip.
Features ComputeFeatures(const AudioClip& clip, const FeatureOptions& options = {});

// The value below which `percent` % of values lie (nearest rank); kEnergyFloorDb if empty.
double Percentile(std::vector<double> values, double percent);
// The same, reordering `values` instead of copying them.
double PercentileInPlace(std::vector<double>& values, double percent);

// The feature track as CSV: `time_ms,log_energy,zcr` (+ `syllable` column when
// in_syllable is given: 1 inside a syllable, 0 outside). Numbers via io::FormatNumber.
std::string FormatFeatureCsv(const FeatureTrack& track, const std::vector<bool>* in_syllable = nullptr);

}  // namespace dvm::audio
