#include "audio/syllable_corpus.h"

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "audio/features.h"
#include "audio/sndfile_audio_source.h"
#include "io/atomic_file.h"

namespace dvm::audio {

SoundExtent MeasureSoundExtent(const AudioClip& clip, double drop_db) {
  // Recordings are often trimmed tight to the sound: in silence on both sides, as a
  // detector will meet them in an utterance, the windows that overlap the first and last
  // samples see it too.
  AudioClip padded;
  padded.sample_rate_hz = clip.sample_rate_hz;
  padded.source_name = clip.source_name;
  const auto pad = static_cast<size_t>(std::ceil(kFineWindowMs * clip.sample_rate_hz / 1000.0));
  padded.start_ms = clip.start_ms - 1000.0 * static_cast<double>(pad) / clip.sample_rate_hz;
  padded.samples.assign(pad, 0.0f);
  padded.samples.insert(padded.samples.end(), clip.samples.begin(), clip.samples.end());
  padded.samples.insert(padded.samples.end(), pad, 0.0f);
  const FeatureTrack fine = ComputeFeatures(padded).fine;
  const auto& e = fine.log_energy_db;
  const auto peak = std::max_element(e.begin(), e.end());
  if (peak == e.end() || *peak <= kEnergyFloorDb) {
    throw std::invalid_argument("'" + clip.source_name + "' is silent");
  }
  size_t first = 0, last = e.size() - 1;
  while (e[first] < *peak - drop_db) ++first;
  while (e[last] < *peak - drop_db) --last;
  return {fine.FrameTimeMs(first), fine.FrameTimeMs(last), *peak};
}

std::vector<IsolatedSyllable> FindIsolatedSyllables(const std::string& root) {
  namespace fs = std::filesystem;
  std::vector<IsolatedSyllable> found;
  std::error_code error;
  if (!fs::is_directory(root, error)) return found;
  for (const auto& folder : fs::directory_iterator(root)) {
    if (!folder.is_directory()) continue;
    for (const auto& file : fs::directory_iterator(folder.path())) {
      if (!file.is_regular_file()) continue;
      found.push_back({file.path().string(), folder.path().filename().string(),
                       file.path().stem().string()});
    }
  }
  std::sort(found.begin(), found.end(),
            [](const IsolatedSyllable& a, const IsolatedSyllable& b) { return a.path < b.path; });
  return found;
}

MixedUtterance MixUtterance(const std::vector<const AudioClip*>& clips,
                            const std::vector<double>& pauses_ms,
                            const std::vector<std::string>& labels, const MixOptions& options) {
  if (clips.empty()) throw std::invalid_argument("MixUtterance: no clips");
  if (pauses_ms.size() + 1 != clips.size()) {
    throw std::invalid_argument("MixUtterance: need one pause between each two clips");
  }
  if (!labels.empty() && labels.size() != clips.size()) {
    throw std::invalid_argument("MixUtterance: one label per clip, or none");
  }
  const double rate = clips.front()->sample_rate_hz;
  std::vector<SoundExtent> extents;
  for (const AudioClip* c : clips) {
    if (c->sample_rate_hz != rate) {
      throw std::invalid_argument("MixUtterance: '" + c->source_name + "' has another sample rate");
    }
    extents.push_back(MeasureSoundExtent(*c));
  }
  // offsets_ms[i]: where clip i's first sample goes in the utterance.
  std::vector<double> offsets_ms;
  double sound_start_ms = options.lead_ms;
  double end_ms = 0.0;
  for (size_t i = 0; i < clips.size(); ++i) {
    const double offset = sound_start_ms - (extents[i].onset_ms - clips[i]->start_ms);
    offsets_ms.push_back(offset);
    const double sound_end_ms = offset + (extents[i].offset_ms - clips[i]->start_ms);
    end_ms = std::max(end_ms, offset + clips[i]->DurationMs());
    if (i + 1 < clips.size()) sound_start_ms = sound_end_ms + pauses_ms[i];
    else end_ms = std::max(end_ms, sound_end_ms + options.tail_ms);
  }
  const double shift_ms = std::min(0.0, *std::min_element(offsets_ms.begin(), offsets_ms.end()));
  MixedUtterance out;
  out.clip.sample_rate_hz = rate;
  out.clip.source_name = "mixed utterance";
  out.clip.samples.assign(static_cast<size_t>(std::ceil((end_ms - shift_ms) * rate / 1000.0)) + 1, 0.0f);
  for (size_t i = 0; i < clips.size(); ++i) {
    const auto first = static_cast<size_t>(std::lround((offsets_ms[i] - shift_ms) * rate / 1000.0));
    const auto& s = clips[i]->samples;
    for (size_t k = 0; k < s.size() && first + k < out.clip.samples.size(); ++k) {
      out.clip.samples[first + k] += s[k];
    }
    const double placed_ms = 1000.0 * static_cast<double>(first) / rate;
    out.truth.push_back({placed_ms + extents[i].onset_ms - clips[i]->start_ms,
                         placed_ms + extents[i].offset_ms - clips[i]->start_ms,
                         labels.empty() ? std::string() : labels[i]});
  }
  double total = 0.0;
  size_t count = 0;
  for (const model::Syllable& t : out.truth) {
    const auto a = static_cast<size_t>(std::max(0.0, t.start_ms * rate / 1000.0));
    const auto b = std::min(out.clip.samples.size(), static_cast<size_t>(t.end_ms * rate / 1000.0));
    for (size_t k = a; k < b; ++k) total += double(out.clip.samples[k]) * out.clip.samples[k];
    count += b > a ? b - a : 0;
  }
  out.speech_power = count > 0 ? total / static_cast<double>(count) : 0.0;
  return out;
}

std::vector<double> SpeechShapingFilter(const std::vector<const AudioClip*>& clips, int order) {
  if (order < 1) throw std::invalid_argument("SpeechShapingFilter: order must be positive");
  std::vector<double> r(static_cast<size_t>(order) + 1, 0.0);
  for (const AudioClip* c : clips) {
    const auto& x = c->samples;
    for (size_t lag = 0; lag < r.size(); ++lag) {
      double sum = 0.0;
      for (size_t n = lag; n < x.size(); ++n) sum += double(x[n]) * x[n - lag];
      r[lag] += sum;
    }
  }
  if (!(r[0] > 0.0)) throw std::invalid_argument("SpeechShapingFilter: the clips are silent");
  // Levinson–Durbin recursion for a[0..order] with a[0] = 1.
  std::vector<double> a(r.size(), 0.0), previous;
  a[0] = 1.0;
  double error = r[0] * (1.0 + 1e-9);
  for (size_t i = 1; i < r.size(); ++i) {
    double acc = r[i];
    for (size_t j = 1; j < i; ++j) acc += a[j] * r[i - j];
    const double k = -acc / error;
    previous = a;
    for (size_t j = 1; j < i; ++j) a[j] = previous[j] + k * previous[i - j];
    a[i] = k;
    error *= 1.0 - k * k;
  }
  return a;
}

void AddNoise(MixedUtterance& utterance, double snr_db, NoiseKind kind,
              const std::vector<double>& speech_shaping, std::mt19937& rng) {
  if (kind == NoiseKind::kSpeechShaped && speech_shaping.size() < 2) {
    throw std::invalid_argument("AddNoise: speech-shaped noise needs the shaping filter");
  }
  auto& x = utterance.clip.samples;
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> noise(x.size());
  if (kind == NoiseKind::kWhite) {
    for (double& v : noise) v = gauss(rng);
  } else {
    const auto& a = speech_shaping;
    std::vector<double> history(a.size(), 0.0);  // y[n-1], y[n-2], … (ring)
    const size_t warm_up = 4096;
    for (size_t n = 0; n < x.size() + warm_up; ++n) {
      double y = gauss(rng);
      for (size_t k = 1; k < a.size(); ++k) y -= a[k] * history[k - 1];
      std::move_backward(history.begin(), history.end() - 1, history.end());
      history[0] = y;
      if (n >= warm_up) noise[n - warm_up] = y;
    }
  }
  double power = 0.0;
  for (double v : noise) power += v * v;
  power /= static_cast<double>(std::max<size_t>(1, noise.size()));
  const double gain = std::sqrt(utterance.speech_power / std::pow(10.0, snr_db / 10.0) / power);
  for (size_t n = 0; n < x.size(); ++n) x[n] += static_cast<float>(gain * noise[n]);
}

namespace {

// libsndfile writing into a string, so the file can be written atomically.
struct MemoryFile {
  std::string bytes;
  sf_count_t position = 0;
};

sf_count_t MemLength(void* user) { return static_cast<sf_count_t>(static_cast<MemoryFile*>(user)->bytes.size()); }
sf_count_t MemSeek(sf_count_t offset, int whence, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const sf_count_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? f->position : MemLength(user);
  f->position = std::max<sf_count_t>(0, base + offset);
  return f->position;
}
sf_count_t MemRead(void* out, sf_count_t count, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const sf_count_t n = std::max<sf_count_t>(0, std::min(count, MemLength(user) - f->position));
  if (n > 0) std::memcpy(out, f->bytes.data() + f->position, static_cast<size_t>(n));
  f->position += n;
  return n;
}
sf_count_t MemWrite(const void* in, sf_count_t count, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const auto end = static_cast<size_t>(f->position + count);
  if (end > f->bytes.size()) f->bytes.resize(end);
  std::memcpy(f->bytes.data() + f->position, in, static_cast<size_t>(count));
  f->position += count;
  return count;
}
sf_count_t MemTell(void* user) { return static_cast<MemoryFile*>(user)->position; }

}  // namespace

void WriteWav(const std::string& path, const AudioClip& clip) {
  for (float v : clip.samples) {
    if (!(std::fabs(v) <= 1.0f)) {
      throw std::invalid_argument("'" + path + "': samples beyond full scale (scale the clip down)");
    }
  }
  SF_VIRTUAL_IO io{MemLength, MemSeek, MemRead, MemWrite, MemTell};
  MemoryFile memory;
  SF_INFO info{};
  info.samplerate = static_cast<int>(std::lround(clip.sample_rate_hz));
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* file = sf_open_virtual(&io, SFM_WRITE, &info, &memory);
  if (file == nullptr) throw std::runtime_error("cannot write '" + path + "': " + sf_strerror(nullptr));
  const sf_count_t written =
      sf_writef_float(file, clip.samples.data(), static_cast<sf_count_t>(clip.samples.size()));
  const int error = sf_error(file);
  sf_close(file);
  ThrowIfSfError(error, "cannot write '" + path + "'");
  if (written != static_cast<sf_count_t>(clip.samples.size())) {
    throw std::runtime_error("cannot write '" + path + "': short write");
  }
  io::WriteFileAtomically(path, memory.bytes);
}

}  // namespace dvm::audio
