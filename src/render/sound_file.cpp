#include "render/sound_file.h"

#include <sndfile.h>

#include <memory>
#include <stdexcept>
#include <vector>

namespace dvm::render {
namespace {

struct SndfileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};

}  // namespace

media::AudioTrack ReadSoundFile(const std::string& path) {
  SF_INFO info{};
  std::unique_ptr<SNDFILE, SndfileCloser> file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file) {
    throw std::runtime_error("cannot read audio '" + path + "': " + sf_strerror(nullptr));
  }
  if (info.channels <= 0 || info.samplerate <= 0 || info.frames <= 0) {
    throw std::runtime_error("audio '" + path + "' holds no samples");
  }
  const size_t channels = static_cast<size_t>(info.channels);
  std::vector<float> interleaved(static_cast<size_t>(info.frames) * channels);
  const sf_count_t read = sf_readf_float(file.get(), interleaved.data(), info.frames);
  if (read <= 0) {
    throw std::runtime_error("cannot read audio '" + path + "': " + sf_strerror(file.get()));
  }
  media::AudioTrack track;
  track.sample_rate_hz = info.samplerate;
  track.samples.resize(static_cast<size_t>(read));
  for (size_t i = 0; i < track.samples.size(); ++i) {
    double sum = 0.0;
    for (size_t c = 0; c < channels; ++c) sum += interleaved[i * channels + c];
    track.samples[i] = static_cast<float>(sum / channels);
  }
  return track;
}

}  // namespace dvm::render
