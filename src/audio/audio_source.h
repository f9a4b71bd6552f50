#pragma once
// Reading the audio of a recording as mono float samples on the stream's clock.
//
//   dvm::audio::AudioClip clip = dvm::audio::ReadAudio("take1.mp4");
//   // clip.samples (mono, about [-1, 1]), clip.sample_rate_hz, clip.start_ms
//
// Two readers sit behind the AudioSource seam: libsndfile for audio files (WAV, FLAC,
// Ogg Vorbis, AIFF …; sndfile_audio_source.h) and libavformat/libavcodec/libswresample
// for the audio stream of any container (MP4, MPG, MKV, MOV …; av_audio_source.h).
// OpenAudioSource picks by extension and falls back to libav when libsndfile does not
// know the format. Channels are averaged to mono; the native sample rate is kept.
//
// Errors (each message names the file): std::runtime_error when the file cannot be read
// (missing, unreadable, truncated, corrupt), std::invalid_argument when it reads but holds
// nothing to work on (no audio stream, zero samples).

#include <memory>
#include <string>
#include <vector>

namespace dvm::audio {

struct AudioClip {
  std::vector<float> samples;  // mono
  double sample_rate_hz = 0.0;
  // Time of samples[0] on the stream's clock: the container's timestamps, in ms, the same
  // clock as the video frame timestamps of the same file (0 for plain audio files).
  double start_ms = 0.0;
  std::string source_name;  // the path it was read from, for messages

  double DurationMs() const;
  // Time of sample index i, ms.
  double SampleTimeMs(double index) const { return start_ms + 1000.0 * index / sample_rate_hz; }
};

class AudioSource {
 public:
  virtual ~AudioSource() = default;
  // Decodes the whole stream. Call once.
  virtual AudioClip ReadAll() = 0;
};

// Opens `path` with the reader that suits it; throws as above when it cannot.
std::unique_ptr<AudioSource> OpenAudioSource(const std::string& path);

// OpenAudioSource(path)->ReadAll(), with a check that the clip has samples.
AudioClip ReadAudio(const std::string& path);

// True for extensions libsndfile is tried first on (.wav .flac .ogg .oga .aif .aiff .au).
bool IsSndfileExtension(const std::string& path);

}  // namespace dvm::audio
