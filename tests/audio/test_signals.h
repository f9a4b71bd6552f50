#pragma once
// Signals made in code for the audio tests: tone bursts with known onsets, noise,
// a crude fricative + vowel syllable. All seeded.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "audio/audio_source.h"

namespace dvm::audio::testing {

inline AudioClip Silence(double duration_ms, double rate_hz = 16000.0) {
  AudioClip clip;
  clip.sample_rate_hz = rate_hz;
  clip.source_name = "test clip";
  clip.samples.assign(static_cast<size_t>(duration_ms * rate_hz / 1000.0), 0.0f);
  return clip;
}

inline size_t Index(const AudioClip& clip, double ms) {
  return static_cast<size_t>(std::lround((ms - clip.start_ms) * clip.sample_rate_hz / 1000.0));
}

// A harmonic "vowel" (f0 and 4 harmonics) from start to end with 5 ms raised-cosine ramps.
inline void AddVowel(AudioClip& clip, double start_ms, double end_ms, double amplitude,
                     double f0_hz = 150.0) {
  const size_t a = Index(clip, start_ms), b = Index(clip, end_ms);
  const double ramp = 0.005 * clip.sample_rate_hz;
  for (size_t i = a; i < b && i < clip.samples.size(); ++i) {
    const double t = static_cast<double>(i) / clip.sample_rate_hz;
    double v = 0.0;
    for (int h = 1; h <= 5; ++h) v += std::sin(2 * M_PI * f0_hz * h * t) / h;
    const double edge = std::min(static_cast<double>(i - a), static_cast<double>(b - i));
    const double gain = edge < ramp ? 0.5 - 0.5 * std::cos(M_PI * edge / ramp) : 1.0;
    clip.samples[i] += static_cast<float>(amplitude * gain * v / 1.5);
  }
}

// High-passed Gaussian noise (first difference): a crude fricative.
inline void AddFrication(AudioClip& clip, double start_ms, double end_ms, double rms,
                         unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, rms / std::sqrt(2.0));
  double previous = 0.0;
  for (size_t i = Index(clip, start_ms); i < Index(clip, end_ms) && i < clip.samples.size(); ++i) {
    const double g = gauss(rng);
    clip.samples[i] += static_cast<float>(g - previous);
    previous = g;
  }
}

inline void AddWhiteNoise(AudioClip& clip, double rms, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, rms);
  for (float& v : clip.samples) v += static_cast<float>(gauss(rng));
}

inline void Scale(AudioClip& clip, double gain, double offset = 0.0) {
  for (float& v : clip.samples) v = static_cast<float>(v * gain + offset);
}

inline std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "dvm_audio_" + name;
}

}  // namespace dvm::audio::testing
