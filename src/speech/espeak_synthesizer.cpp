#include "speech/espeak_synthesizer.h"

#include <espeak-ng/speak_lib.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace dvm::speech {
namespace {

constexpr unsigned kNoiseSeed = 20030301;  // any fixed number

// What one espeak_Synth call produced. espeak's callback has no reliable context pointer
// for audio-only blocks, so the capture in progress is reached through this global,
// guarded by the session lock.
struct Capture {
  std::vector<short> samples;
  std::vector<std::pair<std::string, long>> phonemes;  // name, start sample
};
Capture* g_capture = nullptr;

int OnSynth(short* wav, int count, espeak_EVENT* events) {
  if (g_capture == nullptr) return 0;
  if (wav != nullptr && count > 0) g_capture->samples.insert(g_capture->samples.end(), wav, wav + count);
  for (espeak_EVENT* e = events; e != nullptr && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
    if (e->type != espeakEVENT_PHONEME) continue;
    const char* name = e->id.string;
    g_capture->phonemes.emplace_back(std::string(name, strnlen(name, sizeof(e->id.string))),
                                     static_cast<long>(e->sample));
  }
  return 0;
}

// The library, initialised once per process and terminated at exit.
class Session {
 public:
  static Session& Get() {
    static Session session;
    return session;
  }
  std::mutex& mutex() { return mutex_; }

  int sample_rate_hz() {
    if (sample_rate_hz_ == 0) {
      const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                         espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
      if (rate <= 0) {
        throw std::runtime_error("cannot initialise espeak-ng (is espeak-ng-data installed?)");
      }
      espeak_SetSynthCallback(OnSynth);
      sample_rate_hz_ = rate;
    }
    return sample_rate_hz_;
  }

  void Configure(const SpeechOptions& options) {
    if (options.voice != voice_) {
      if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK) {
        throw std::runtime_error("espeak-ng has no voice '" + options.voice + "'");
      }
      voice_ = options.voice;
    }
    espeak_SetParameter(espeakRATE, options.rate_wpm, 0);
    espeak_SetParameter(espeakPITCH, options.pitch, 0);
  }

  Capture Speak(const std::string& text) {
    Capture capture;
    g_capture = &capture;
    // espeak-ng draws the noise of fricatives from rand(), whose shared state other
    // libraries in the process seed and use as they please. A private state, seeded the
    // same for every syllable, makes the speech reproducible and leaves theirs untouched.
    char noise_state[64];
    char* shared_state = initstate(kNoiseSeed, noise_state, sizeof(noise_state));
    const espeak_ERROR status = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                             espeakCHARS_UTF8, nullptr, nullptr);
    setstate(shared_state);
    g_capture = nullptr;
    if (status != EE_OK) throw std::runtime_error("espeak-ng failed to speak '" + text + "'");
    return capture;
  }

  ~Session() {
    if (sample_rate_hz_ != 0) espeak_Terminate();
  }

 private:
  Session() = default;
  std::mutex mutex_;
  int sample_rate_hz_ = 0;
  std::string voice_;
};

bool IsPause(const std::string& phoneme) { return phoneme.empty() || phoneme[0] == '_'; }

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

// The syllable's phonemes and times within one capture, offset by offset_ms.
SpokenSyllable ReadSyllable(const model::PinyinSyllable& syllable, const Capture& capture,
                            double rate_hz, double offset_ms) {
  SpokenSyllable spoken;
  spoken.pinyin = syllable.written;
  const auto& events = capture.phonemes;
  const auto to_ms = [&](long sample) { return offset_ms + sample * 1000.0 / rate_hz; };
  for (size_t k = 0; k < events.size(); ++k) {
    if (IsPause(events[k].first)) continue;
    const long end = k + 1 < events.size() ? events[k + 1].second
                                            : static_cast<long>(capture.samples.size());
    spoken.phonemes.push_back({events[k].first, to_ms(events[k].second), to_ms(end)});
  }
  const std::string quoted = "espeak-ng on syllable '" + syllable.written + "'";
  if (spoken.phonemes.empty()) throw std::runtime_error(quoted + ": no phoneme events");
  if (!syllable.initial.empty() && spoken.phonemes.size() < 2) {
    throw std::runtime_error(quoted + ": the initial '" + syllable.initial +
                             "' and the final are not separate phonemes");
  }
  spoken.start_ms = spoken.phonemes.front().start_ms;
  spoken.end_ms = spoken.phonemes.back().end_ms;
  spoken.initial_end_ms = syllable.initial.empty() ? spoken.start_ms : spoken.phonemes[1].start_ms;
  if (!(spoken.end_ms > spoken.initial_end_ms)) {
    throw std::runtime_error(quoted + ": the final has no duration");
  }
  return spoken;
}

void AppendSilence(std::vector<float>* samples, double duration_ms, int rate_hz) {
  samples->resize(samples->size() + static_cast<size_t>(std::lround(duration_ms * rate_hz / 1000.0)), 0.0f);
}

}  // namespace

bool SpeechOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (voice.empty()) return fail("the espeak voice must not be empty");
  if (rate_wpm < espeakRATE_MINIMUM || rate_wpm > espeakRATE_MAXIMUM) {
    return fail("the speaking rate must lie in 80..450 words per minute");
  }
  if (pitch < 0 || pitch > 100) return fail("the pitch must lie in 0..100");
  for (double ms : {lead_ms, pause_ms, tail_ms}) {
    if (!(ms >= 0.0 && ms < 1e7)) return fail("lead, pause and tail must be zero or positive ms");
  }
  return true;
}

double SpokenUtterance::duration_ms() const {
  return sample_rate_hz > 0 ? samples.size() * 1000.0 / sample_rate_hz : 0.0;
}

std::string EspeakText(const model::PinyinSyllable& syllable) {
  std::string final_written = ReplaceAll(syllable.final_written, "\xC3\xBC", "v");
  return syllable.initial + final_written + std::to_string(syllable.tone);
}

SpokenUtterance SpeakSyllables(const std::vector<model::PinyinSyllable>& syllables,
                               const SpeechOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("speech options: " + why);
  if (syllables.empty()) throw std::invalid_argument("speech: no syllables to speak");

  Session& session = Session::Get();
  std::lock_guard<std::mutex> lock(session.mutex());
  SpokenUtterance out;
  out.sample_rate_hz = session.sample_rate_hz();
  session.Configure(options);
  const double rate_hz = out.sample_rate_hz;

  AppendSilence(&out.samples, options.lead_ms, out.sample_rate_hz);
  for (size_t i = 0; i < syllables.size(); ++i) {
    if (i > 0) AppendSilence(&out.samples, options.pause_ms, out.sample_rate_hz);
    const Capture capture = session.Speak(EspeakText(syllables[i]));
    const double offset_ms = out.samples.size() * 1000.0 / rate_hz;
    out.syllables.push_back(ReadSyllable(syllables[i], capture, rate_hz, offset_ms));
    for (short s : capture.samples) out.samples.push_back(static_cast<float>(s) / 32768.0f);
  }
  AppendSilence(&out.samples, options.tail_ms, out.sample_rate_hz);

  model::Timeline& timeline = out.timeline;
  double t = 0.0;
  for (size_t i = 0; i < syllables.size(); ++i) {
    const SpokenSyllable& s = out.syllables[i];
    if (s.start_ms > t) timeline.phones.push_back({t, s.start_ms, model::kSilence});
    timeline.syllables.push_back({s.start_ms, s.end_ms, s.pinyin});
    for (model::Phone& phone :
         model::SyllablePhonesSplit(syllables[i], s.start_ms, s.initial_end_ms, s.end_ms)) {
      timeline.phones.push_back(std::move(phone));
    }
    t = s.end_ms;
  }
  if (out.duration_ms() > t) timeline.phones.push_back({t, out.duration_ms(), model::kSilence});
  return out;
}

}  // namespace dvm::speech
