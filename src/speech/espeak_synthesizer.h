#pragma once
// Mandarin syllables spoken by espeak-ng (libespeak-ng, voice `cmn-latn-pinyin`), with the
// true phone times taken from its phoneme events: speech whose segmentation is known.
//
// Each syllable is synthesised on its own (synchronous mode, phoneme events on) and the
// pieces are laid end to end: lead_ms of silence, syllable, pause_ms, syllable, …,
// tail_ms. Inside a syllable espeak reports one event per phoneme with its sample
// position; a phoneme ends where the next event (phoneme or pause) begins. From those:
//   start_ms        the first phoneme's start (espeak's own leading silence excluded);
//   initial_end_ms  where the initial (声母) gives way to the final (韵母): the start of
//                   the second phoneme when the syllable has an initial (espeak speaks
//                   every Mandarin initial as one phoneme), else start_ms;
//   end_ms          the last phoneme's end.
// The phone timeline names visemes: the initial as spelled, and the final split into its
// visemes by model::ParsePinyin's fractions between initial_end_ms and end_ms
// (model::SyllablePhonesSplit), with `sil` phones filling the gaps.
//
// espeak-ng keeps global state: calls are serialised by a process-wide lock and the
// library is initialised once, on first use (it cannot be initialised again after
// espeak_Terminate). Its wave generator also carries state from one call to the next
// (pitch flutter), so a syllable spoken again later in the same process may come out a
// few samples longer or shorter; a fresh process speaking the same sequence gives the
// same samples, which is what makes `dvm render-corpus` reproducible.
//
//   auto syllables = dvm::model::ParsePinyinList("ba1 ma3");
//   dvm::speech::SpokenUtterance u = dvm::speech::SpeakSyllables(syllables, {});
//   // u.samples at u.sample_rate_hz (22050); u.syllables[1].initial_end_ms: m → a;
//   // u.timeline.phones: sil b a sil m a sil

#include <string>
#include <vector>

#include "model/pinyin.h"
#include "model/timeline.h"

namespace dvm::speech {

struct SpeechOptions {
  std::string voice = "cmn-latn-pinyin";
  int rate_wpm = 140;    // espeak speaking rate, 80..450 words per minute
  int pitch = 50;        // espeak base pitch, 0..100
  double lead_ms = 300.0;   // silence before the first syllable's audio
  double pause_ms = 400.0;  // silence between one syllable's audio and the next
  double tail_ms = 300.0;   // silence after the last syllable's audio

  bool IsValid(std::string* why) const;
};

// One espeak phoneme event, e.g. "ts." (zh), "A", "N"; times on the utterance clock.
struct EspeakPhoneme {
  std::string name;
  double start_ms = 0.0;
  double end_ms = 0.0;
};

struct SpokenSyllable {
  std::string pinyin;  // as written
  double start_ms = 0.0;
  double initial_end_ms = 0.0;  // == start_ms for a syllable without an initial
  double end_ms = 0.0;
  std::vector<EspeakPhoneme> phonemes;  // espeak's own, pauses excluded
};

struct SpokenUtterance {
  std::vector<float> samples;  // mono, [-1, 1]
  int sample_rate_hz = 0;
  std::vector<SpokenSyllable> syllables;
  model::Timeline timeline;  // syllables (pinyin) and phones (visemes, sil) covering the audio

  double duration_ms() const;
};

// Speaks the syllables in order. Throws std::invalid_argument for bad options or an empty
// list, std::runtime_error when espeak-ng cannot be initialised, lacks the voice, or
// produces no phonemes (or no separate initial) for a syllable.
SpokenUtterance SpeakSyllables(const std::vector<model::PinyinSyllable>& syllables,
                               const SpeechOptions& options);

// The text handed to espeak for one syllable: initial + final as spelled, ü as v, tone
// digit ("lü4" → "lv4", "ma" → "ma5").
std::string EspeakText(const model::PinyinSyllable& syllable);

}  // namespace dvm::speech
