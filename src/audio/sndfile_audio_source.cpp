#include "audio/sndfile_audio_source.h"

#include <sndfile.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace dvm::audio {

struct SndfileAudioSource::Handle {
  struct Close {
    void operator()(SNDFILE* file) const { sf_close(file); }
  };
  std::unique_ptr<SNDFILE, Close> file;
  SF_INFO info{};
};

namespace {

// libsndfile reads a WAV/AIFF whose data chunk is cut short without complaint and only
// notes it in its log ("data : 32000 (should be 9956)"). Streamed files declare 0 or
// 0xFFFFFFFF and are not damaged.
bool LogShowsTruncatedData(SNDFILE* file) {
  char log[8192] = {0};
  sf_command(file, SFC_GET_LOG_INFO, log, sizeof(log));
  for (const char* line = log; line != nullptr && *line != '\0';) {
    unsigned long long declared = 0, actual = 0;
    if (std::sscanf(line, "data : %llu (should be %llu)", &declared, &actual) == 2 &&
        declared > 0 && declared < 0xFFFFFFF0ULL && actual < declared) {
      return true;
    }
    line = std::strchr(line, '\n');
    if (line != nullptr) ++line;
  }
  return false;
}

// An Ogg stream ends with a page flagged end-of-stream; a file cut short does not (Ogg
// headers hold no length, so libsndfile cannot tell).
bool OggLacksEndOfStream(const std::string& path, const SF_INFO& info) {
  if ((info.format & SF_FORMAT_TYPEMASK) != SF_FORMAT_OGG) return false;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  std::vector<unsigned char> tail(65536 + 27);
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  const long start = std::max(0L, size - static_cast<long>(tail.size()));
  std::fseek(f, start, SEEK_SET);
  const size_t got = std::fread(tail.data(), 1, tail.size(), f);
  std::fclose(f);
  for (size_t i = got >= 27 ? got - 27 : 0;; --i) {
    if (std::memcmp(&tail[i], "OggS", 4) == 0) return (tail[i + 5] & 0x04) == 0;
    if (i == 0) return false;
  }
}

}  // namespace

void ThrowIfSfError(int code, const std::string& context) {
  if (code != SF_ERR_NO_ERROR) throw std::runtime_error(context + ": " + sf_error_number(code));
}

bool SndfileAudioSource::CanOpen(const std::string& path) {
  SF_INFO info{};
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, &info);
  if (file == nullptr) return false;
  sf_close(file);
  return true;
}

SndfileAudioSource::SndfileAudioSource(std::string path)
    : path_(std::move(path)), handle_(std::make_unique<Handle>()) {
  handle_->file.reset(sf_open(path_.c_str(), SFM_READ, &handle_->info));
  if (!handle_->file) {
    throw std::runtime_error("cannot open audio file '" + path_ + "': " + sf_strerror(nullptr));
  }
  if (handle_->info.channels < 1 || handle_->info.samplerate <= 0) {
    throw std::runtime_error("'" + path_ + "': no channels or no sample rate in the header");
  }
  if (LogShowsTruncatedData(handle_->file.get()) || OggLacksEndOfStream(path_, handle_->info)) {
    throw std::runtime_error("'" + path_ + "' is truncated: its audio data end before the file says they do");
  }
}

SndfileAudioSource::~SndfileAudioSource() = default;

AudioClip SndfileAudioSource::ReadAll() {
  const SF_INFO& info = handle_->info;
  const int channels = info.channels;
  AudioClip clip;
  clip.sample_rate_hz = info.samplerate;
  clip.source_name = path_;
  // A damaged Ogg file can report any frame count; reserve only what the file could hold.
  constexpr sf_count_t kMaxReserve = sf_count_t{1} << 28;
  if (info.frames > 0 && info.frames < kMaxReserve) clip.samples.reserve(static_cast<size_t>(info.frames));

  if (channels == 1) {
    // Straight into the clip: the whole declared length in one call, then small blocks
    // for whatever a header that under-reports (or states no length) leaves.
    if (info.frames > 0 && info.frames < kMaxReserve) {
      clip.samples.resize(static_cast<size_t>(info.frames));
      const sf_count_t got = sf_readf_float(handle_->file.get(), clip.samples.data(), info.frames);
      clip.samples.resize(static_cast<size_t>(std::max<sf_count_t>(got, 0)));
    }
    float rest[4096];
    for (;;) {
      const sf_count_t got = sf_readf_float(handle_->file.get(), rest, 4096);
      if (got <= 0) break;
      clip.samples.insert(clip.samples.end(), rest, rest + got);
    }
  }
  if (channels > 1) {
    constexpr sf_count_t kBlockFrames = 16384;
    std::vector<float> block(static_cast<size_t>(kBlockFrames * channels));
    const float scale = 1.0f / static_cast<float>(channels);
    for (;;) {
      const sf_count_t got = sf_readf_float(handle_->file.get(), block.data(), kBlockFrames);
      if (got <= 0) break;
      for (sf_count_t f = 0; f < got; ++f) {
        const float* frame = &block[static_cast<size_t>(f * channels)];
        float sum = 0.0f;
        for (int c = 0; c < channels; ++c) sum += frame[c];
        clip.samples.push_back(sum * scale);
      }
    }
  }
  ThrowIfSfError(sf_error(handle_->file.get()), "cannot decode '" + path_ + "'");
  // libsndfile stops quietly at the end of the data; a header that promised more means the
  // file was cut short (Ogg Vorbis and FLAC report their true length, so any shortfall is
  // damage).
  const auto expected = static_cast<sf_count_t>(info.frames);
  if (info.frames > 0 && info.frames != SF_COUNT_MAX &&
      static_cast<sf_count_t>(clip.samples.size()) < expected) {
    throw std::runtime_error("'" + path_ + "' is truncated or corrupt: its header promises " +
                             std::to_string(expected) + " frames, " +
                             std::to_string(clip.samples.size()) + " could be read");
  }
  return clip;
}

}  // namespace dvm::audio
