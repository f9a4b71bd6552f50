#pragma once
// libsndfile reader (WAV, FLAC, Ogg Vorbis, AIFF, AU …), behind AudioSource.
//
//   dvm::audio::SndfileAudioSource source("take1.wav");   // throws if it cannot open
//   dvm::audio::AudioClip clip = source.ReadAll();
//
// A file shorter than its header promises (truncated) or whose data fail to decode throws
// std::runtime_error naming the file. start_ms is 0: plain audio files have no clock.

#include <memory>
#include <string>

#include "audio/audio_source.h"

namespace dvm::audio {

// Throws std::runtime_error "<context>: <sf_error_number text>" when code is not 0.
void ThrowIfSfError(int code, const std::string& context);

class SndfileAudioSource : public AudioSource {
 public:
  explicit SndfileAudioSource(std::string path);
  ~SndfileAudioSource() override;
  AudioClip ReadAll() override;

  // True when libsndfile recognises the file's format (used to fall back to libav).
  static bool CanOpen(const std::string& path);

 private:
  struct Handle;
  std::string path_;
  std::unique_ptr<Handle> handle_;
};

}  // namespace dvm::audio
