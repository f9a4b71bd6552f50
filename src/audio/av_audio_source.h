#pragma once
// libavformat/libavcodec/libswresample reader for the audio stream of any container
// (MP4, MPG, MKV, MOV, and audio files FFmpeg knows), behind AudioSource.
//
//   dvm::audio::AvAudioSource source("take1.mp4");   // throws if there is no audio stream
//   dvm::audio::AudioClip clip = source.ReadAll();
//
// The "best" audio stream is decoded and its channels averaged to mono float at its own
// sample rate.
// start_ms is the first decoded frame's timestamp (else the stream's start_time) in the
// stream time base, converted to ms: the clock video frame timestamps use. A packet that
// fails to decode, or a stream that ends well before the duration its header declares,
// throws std::runtime_error naming the file.

#include <memory>
#include <string>

#include "audio/audio_source.h"

namespace dvm::audio {

class AvAudioSource : public AudioSource {
 public:
  explicit AvAudioSource(std::string path);
  ~AvAudioSource() override;
  AudioClip ReadAll() override;

 private:
  struct State;
  std::string path_;
  std::unique_ptr<State> state_;
};

}  // namespace dvm::audio
