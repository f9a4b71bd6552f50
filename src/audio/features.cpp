#include "audio/features.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "io/curve_csv.h"

namespace dvm::audio {
namespace {

// Per-tick sums of the mean-removed samples, and crossing counts.
struct Ticks {
  int samples_per_tick = 0;
  double tick_ms = 0.0;
  std::vector<double> sum;
  std::vector<double> sum_sq;
  std::vector<double> diff_sq;  // of the first difference x[i] - x[i-1]
  std::vector<int> crossings;
};

double Mean(const std::vector<float>& x) {
  // Float partial sums over short blocks (vectorised), added up in double.
  double total = 0.0;
  constexpr size_t kBlock = 1024;
  for (size_t start = 0; start < x.size(); start += kBlock) {
    const size_t end = std::min(x.size(), start + kBlock);
    float partial[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    size_t i = start;
    for (; i + 8 <= end; i += 8) {
      for (int k = 0; k < 8; ++k) partial[k] += x[i + static_cast<size_t>(k)];
    }
    for (; i < end; ++i) partial[0] += x[i];
    for (float p : partial) total += p;
  }
  return x.empty() ? 0.0 : total / static_cast<double>(x.size());
}

void SumTicks(const std::vector<float>& x, double mean, Ticks& ticks) {
  const size_t n = static_cast<size_t>(ticks.samples_per_tick);
  const size_t count = x.size() / n;
  ticks.sum.assign(count, 0.0);
  ticks.sum_sq.assign(count, 0.0);
  const float m = static_cast<float>(mean);
  for (size_t t = 0; t < count; ++t) {
    const float* p = x.data() + t * n;
    // Four partial sums let the compiler vectorise; a tick is short enough for float.
    float s[4] = {0, 0, 0, 0}, q[4] = {0, 0, 0, 0};
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      for (int k = 0; k < 4; ++k) {
        const float v = p[i + k] - m;
        s[k] += v;
        q[k] += v * v;
      }
    }
    for (; i < n; ++i) {
      const float v = p[i] - m;
      s[0] += v;
      q[0] += v * v;
    }
    ticks.sum[t] = static_cast<double>(s[0]) + s[1] + s[2] + s[3];
    ticks.sum_sq[t] = static_cast<double>(q[0]) + q[1] + q[2] + q[3];
  }
}

void CountCrossings(const std::vector<float>& x, double mean, double sample_rate_hz,
                    double dead_band, Ticks& ticks) {
  const size_t n = static_cast<size_t>(ticks.samples_per_tick);
  ticks.crossings.assign(ticks.sum.size(), 0);
  ticks.diff_sq.assign(ticks.sum.size(), 0.0);
  // One-pole DC blocker y[i] = x[i] - x[i-1] + r·y[i-1] with its corner near 20 Hz.
  const float r = static_cast<float>(std::exp(-2.0 * M_PI * 20.0 / sample_rate_hz));
  const float band = static_cast<float>(dead_band);
  const float m = static_cast<float>(mean);
  float previous = 0.0f, y = 0.0f;
  int state = 0;  // +1 above the band, -1 below, 0 not yet outside it
  for (size_t t = 0; t < ticks.crossings.size(); ++t) {
    int count = 0;
    float diff_sq = 0.0f;
    const float* p = x.data() + t * n;
    for (size_t i = 0; i < n; ++i) {
      const float v = p[i] - m;
      const float d = v - previous;
      diff_sq += d * d;
      y = d + r * y;
      previous = v;
      const int side = (y > band) - (y < -band);
      count += (side != 0) & (side == -state);
      state = side != 0 ? side : state;
    }
    ticks.crossings[t] = count;
    ticks.diff_sq[t] = diff_sq;
  }
}

FeatureTrack TrackFromTicks(const Ticks& ticks, int window_ticks, int hop_ticks,
                            double start_ms) {
  FeatureTrack track;
  track.window_ms = window_ticks * ticks.tick_ms;
  track.hop_ms = hop_ticks * ticks.tick_ms;
  track.first_frame_ms = start_ms + 0.5 * track.window_ms;
  const size_t count = ticks.sum.size();
  const size_t w = static_cast<size_t>(window_ticks);
  const size_t frames = count >= w ? 1 + (count - w) / static_cast<size_t>(hop_ticks) : 0;
  track.log_energy_db.resize(frames);
  track.zcr_per_s.resize(frames);
  if (!ticks.diff_sq.empty()) track.diff_energy_db.resize(frames);
  const double samples = static_cast<double>(window_ticks) * ticks.samples_per_tick;
  const double floor = std::pow(10.0, kEnergyFloorDb / 10.0);
  for (size_t k = 0; k < frames; ++k) {
    const size_t first = k * static_cast<size_t>(hop_ticks);
    double s = 0.0, q = 0.0, d = 0.0;
    int c = 0;
    for (size_t t = first; t < first + w; ++t) {
      s += ticks.sum[t];
      q += ticks.sum_sq[t];
      if (!ticks.crossings.empty()) {
        c += ticks.crossings[t];
        d += ticks.diff_sq[t];
      }
    }
    const double variance = std::max(q / samples - (s / samples) * (s / samples), floor);
    track.log_energy_db[k] = 10.0 * std::log10(variance);
    track.zcr_per_s[k] = 1000.0 * c / track.window_ms;
    if (!track.diff_energy_db.empty()) {
      track.diff_energy_db[k] = 10.0 * std::log10(std::max(d / samples, floor));
    }
  }
  return track;
}

}  // namespace

bool FeatureOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (!(window_ms >= 2.0 && window_ms <= 1000.0)) return fail("window_ms must lie in [2, 1000]");
  if (!(hop_ms >= 1.0 && hop_ms <= window_ms)) return fail("hop_ms must lie in [1, window_ms]");
  if (!(dead_band_noise_factor >= 0.0 && std::isfinite(dead_band_noise_factor))) {
    return fail("dead_band_noise_factor must be zero or positive");
  }
  if (!(min_dead_band >= 0.0 && min_dead_band < 1.0)) return fail("min_dead_band must lie in [0, 1)");
  if (!(noise_percentile >= 0.0 && noise_percentile <= 100.0)) {
    return fail("noise_percentile must lie in [0, 100]");
  }
  return true;
}

double Percentile(std::vector<double> values, double percent) {
  return PercentileInPlace(values, percent);
}

double PercentileInPlace(std::vector<double>& values, double percent) {
  if (values.empty()) return kEnergyFloorDb;
  const size_t k = static_cast<size_t>(
      std::clamp(percent / 100.0 * static_cast<double>(values.size() - 1), 0.0,
                 static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

size_t FeatureTrack::NearestFrame(double time_ms) const {
  if (size() == 0) return 0;
  const double k = std::round((time_ms - first_frame_ms) / hop_ms);
  return static_cast<size_t>(std::clamp(k, 0.0, static_cast<double>(size() - 1)));
}

Features ComputeFeatures(const AudioClip& clip, const FeatureOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("feature options: " + why);
  if (!(clip.sample_rate_hz >= 1000.0)) {
    throw std::invalid_argument("'" + clip.source_name + "': sample rate below 1 kHz");
  }
  // Fresh memory costs a page fault per 4 KiB, which on some machines costs more than
  // the arithmetic: the per-tick sums reuse one thread's buffers from call to call.
  thread_local Ticks ticks;
  ticks.crossings.clear();  // none yet: the first pass below measures energy only
  ticks.diff_sq.clear();
  ticks.samples_per_tick = std::max(1, static_cast<int>(std::lround(clip.sample_rate_hz / 1000.0)));
  ticks.tick_ms = 1000.0 * ticks.samples_per_tick / clip.sample_rate_hz;
  const int window_ticks = std::max(1, static_cast<int>(std::lround(options.window_ms / ticks.tick_ms)));
  const int hop_ticks = std::max(1, static_cast<int>(std::lround(options.hop_ms / ticks.tick_ms)));
  const int fine_ticks = static_cast<int>(std::lround(kFineWindowMs / ticks.tick_ms));
  if (clip.samples.size() < static_cast<size_t>(window_ticks) * ticks.samples_per_tick) {
    throw std::invalid_argument("'" + clip.source_name + "' is shorter than one " +
                                std::to_string(options.window_ms) + " ms analysis window");
  }

  const double mean = Mean(clip.samples);
  SumTicks(clip.samples, mean, ticks);
  Features features;
  // Energies first (no crossings yet) to learn the noise level the dead band scales with.
  const FeatureTrack energy_only = TrackFromTicks(ticks, window_ticks, hop_ticks, clip.start_ms);
  features.noise_floor_db = Percentile(energy_only.log_energy_db, options.noise_percentile);
  const double noise_rms = std::pow(10.0, features.noise_floor_db / 20.0);
  // A recording without quiet frames has no noise to measure: the band never takes more
  // than a quarter of the loudest frame's RMS, so a steady tone still crosses.
  const double loudest_db = *std::max_element(energy_only.log_energy_db.begin(), energy_only.log_energy_db.end());
  const double ceiling = 0.25 * std::pow(10.0, loudest_db / 20.0);
  features.dead_band = std::max(options.min_dead_band,
                                std::min(options.dead_band_noise_factor * noise_rms, ceiling));
  CountCrossings(clip.samples, mean, clip.sample_rate_hz, features.dead_band, ticks);
  features.track = TrackFromTicks(ticks, window_ticks, hop_ticks, clip.start_ms);
  features.fine = TrackFromTicks(ticks, fine_ticks, 1, clip.start_ms);
  return features;
}

std::string FormatFeatureCsv(const FeatureTrack& track, const std::vector<bool>* in_syllable) {
  if (in_syllable != nullptr && in_syllable->size() != track.size()) {
    throw std::invalid_argument("FormatFeatureCsv: one syllable flag per frame is needed");
  }
  std::ostringstream out;
  out << "time_ms,log_energy,zcr" << (in_syllable ? ",syllable" : "") << "\n";
  for (size_t k = 0; k < track.size(); ++k) {
    out << io::FormatNumber(track.FrameTimeMs(k)) << ','
        << io::FormatNumber(track.log_energy_db[k]) << ',' << io::FormatNumber(track.zcr_per_s[k]);
    if (in_syllable) out << ',' << ((*in_syllable)[k] ? 1 : 0);
    out << '\n';
  }
  return out.str();
}

}  // namespace dvm::audio
