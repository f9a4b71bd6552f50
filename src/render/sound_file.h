#pragma once
// Reads the soundtrack for a render (`dvm render --audio A.wav`) through libsndfile: any
// format it reads (WAV, FLAC, Ogg Vorbis …), several channels averaged to mono.
//
//   dvm::media::AudioTrack audio = dvm::render::ReadSoundFile("take1.wav");

#include <string>

#include "media/video_writer.h"

namespace dvm::render {

// Throws std::runtime_error naming the file when it cannot be read or holds no samples.
media::AudioTrack ReadSoundFile(const std::string& path);

}  // namespace dvm::render
