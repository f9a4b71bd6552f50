#pragma once
// Building benchmark utterances from isolated syllable recordings with known truth — the
// audio counterpart of `render-corpus`: used by bench/ and by the tests.
//
//   auto pool = dvm::audio::FindIsolatedSyllables("/usr/share/gcin-voice/ogg");
//   std::vector<dvm::audio::AudioClip> clips = …;          // ReadAudio of chosen items
//   auto u = dvm::audio::MixUtterance(pointers, pauses_ms, {});
//   dvm::audio::AddNoise(u, 20.0, dvm::audio::NoiseKind::kWhite, {}, rng);
//   dvm::audio::WriteWav("u.wav", u.clip);
//
// Truth: a syllable's sound runs from the first to the last 10 ms window (1 ms apart,
// times at the window centres) whose energy is within drop_db (35) of the loudest window
// of its clean isolated recording (MeasureSoundExtent), the recording set in silence
// (zeros) so that windows overlapping its first and last samples count: gcin-voice's
// files are cut tight around the sound.

#include <random>
#include <string>
#include <vector>

#include "audio/audio_source.h"
#include "model/timeline.h"

namespace dvm::audio {

struct SoundExtent {
  double onset_ms = 0.0;  // on the clip's clock
  double offset_ms = 0.0;
  double peak_db = 0.0;
};

// Throws std::invalid_argument when the clip is shorter than 25 ms or silent.
SoundExtent MeasureSoundExtent(const AudioClip& clip, double drop_db = 35.0);

struct IsolatedSyllable {
  std::string path;
  std::string label;    // the folder name: the syllable (gcin-voice: zhuyin + tone digit)
  std::string speaker;  // the file stem
};

// Files laid out as root/<syllable>/<speaker>.<ext> (gcin-voice's layout), sorted by
// path; empty when root does not exist.
std::vector<IsolatedSyllable> FindIsolatedSyllables(const std::string& root);

struct MixOptions {
  double lead_ms = 300.0;  // silence before the first syllable's sound
  double tail_ms = 300.0;  // after the last one's
};

struct MixedUtterance {
  AudioClip clip;
  std::vector<model::Syllable> truth;  // sound extents on clip's clock, labels as given
  double speech_power = 0.0;           // mean square over the truth intervals
};

// Places the clips (one sample rate) so that pauses_ms[i] separates the sound of clip i
// from that of clip i + 1 (extents measured with MeasureSoundExtent); the clips' quiet
// margins overlap and add. labels may be empty.
MixedUtterance MixUtterance(const std::vector<const AudioClip*>& clips,
                            const std::vector<double>& pauses_ms,
                            const std::vector<std::string>& labels, const MixOptions& options);

enum class NoiseKind { kWhite, kSpeechShaped };

// All-pole filter 1/A(z) (a[0] = 1) fitted by Levinson–Durbin to the long-term average
// autocorrelation of the clips: white noise through it has the speech's long-term spectrum.
std::vector<double> SpeechShapingFilter(const std::vector<const AudioClip*>& clips, int order = 16);

// Adds steady Gaussian noise at speech_power / noise power = snr_db. speech_shaping (from
// SpeechShapingFilter) is needed for kSpeechShaped.
void AddNoise(MixedUtterance& utterance, double snr_db, NoiseKind kind,
              const std::vector<double>& speech_shaping, std::mt19937& rng);

// 16-bit PCM WAV, written atomically; samples beyond ±1 throw std::invalid_argument.
void WriteWav(const std::string& path, const AudioClip& clip);

}  // namespace dvm::audio
