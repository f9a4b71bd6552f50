#include "audio/audio_source.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "audio/av_audio_source.h"
#include "audio/sndfile_audio_source.h"

namespace dvm::audio {

double AudioClip::DurationMs() const {
  return sample_rate_hz > 0.0 ? 1000.0 * static_cast<double>(samples.size()) / sample_rate_hz : 0.0;
}

bool IsSndfileExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* known : {".wav", ".flac", ".ogg", ".oga", ".aif", ".aiff", ".au"}) {
    if (ext == known) return true;
  }
  return false;
}

std::unique_ptr<AudioSource> OpenAudioSource(const std::string& path) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) {
    throw std::runtime_error("cannot open '" + path + "': no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw std::runtime_error("cannot open '" + path + "': it is a folder");
  }
  if (std::filesystem::file_size(path, error) == 0 && !error) {
    throw std::runtime_error("cannot read audio from '" + path + "': the file is empty");
  }
  // libsndfile is the faster and stricter reader for plain audio files; anything it does
  // not recognise (Opus in Ogg, MP3 in WAV, any container) goes to libav.
  if (IsSndfileExtension(path) && SndfileAudioSource::CanOpen(path)) {
    return std::make_unique<SndfileAudioSource>(path);
  }
  return std::make_unique<AvAudioSource>(path);
}

AudioClip ReadAudio(const std::string& path) {
  AudioClip clip = OpenAudioSource(path)->ReadAll();
  if (clip.samples.empty()) throw std::invalid_argument("'" + path + "' has no audio samples");
  if (!(clip.sample_rate_hz > 0.0)) {
    throw std::invalid_argument("'" + path + "' has no sample rate");
  }
  return clip;
}

}  // namespace dvm::audio
