#pragma once
// `dvm render-corpus` as a library call: a training corpus whose answer is known.
//
// For each recording of a syllable list, espeak-ng speaks the syllables (with silence
// before, between and after: speech::SpeechOptions), its phoneme events give the true
// phone times, the reference model's curves along those phones are rendered as a talking
// mouth, and the writer puts into the output folder
//   NAME.mp4         the video with the espeak audio;
//   NAME.TextGrid    the true labels (tiers `syllables` and `phones`);
//   NAME.truth.csv   the truth track (see video_renderer.h);
// and finally manifest.tsv (SPEC §3: `NAME.mp4<TAB>pinyin …`, grouped, `#` comments).
//
// Groups, as the paper records them: `final` — single-shape finals alone (a1, o2, e4,
// yi1, wu3, yu2, er2 …: no initial, one viseme); `cv` — initial + final syllables (ba1,
// zhi4, shuang1 …); anything else (zero-initial compound finals such as ai4, or lines
// mixing the two) is `other`. Recordings are named GROUP_SYLLABLES (`final_a1`,
// `cv_ba1_ma1`), with _2, _3 … for repeats, and listed finals first.
//
// One speaker: every recording shares the look of scene.speaker_seed and MW0; the
// perturbations of recording k use scene.seed + k.
//
//   auto recordings = dvm::render::ReadSyllableList("samples/corpus/syllables.txt");
//   dvm::render::CorpusReport r = dvm::render::RenderCorpus(recordings, model, {}, "corpus");

#include <functional>
#include <string>
#include <vector>

#include "model/pinyin.h"
#include "model/viseme_model.h"
#include "render/video_renderer.h"
#include "speech/espeak_synthesizer.h"

namespace dvm::render {

struct CorpusRecording {
  std::string name;   // file stem, unique in the corpus
  std::string group;  // "final", "cv" or "other"
  std::vector<model::PinyinSyllable> syllables;
};

// A syllable list: one recording per line, its pinyin syllables separated by spaces;
// `#` starts a comment, blank lines are skipped. Returns the recordings grouped and named
// as above. Throws std::invalid_argument naming the file and line of a bad syllable or an
// empty list, std::runtime_error when the file cannot be read.
std::vector<CorpusRecording> ReadSyllableList(const std::string& path);
std::vector<CorpusRecording> ParseSyllableList(const std::string& text, const std::string& source_name);

// The manifest text for these recordings (media paths NAME.mp4, relative to the folder).
std::string FormatManifest(const std::vector<CorpusRecording>& recordings);

struct CorpusOptions {
  RenderOptions render;
  speech::SpeechOptions speech;

  bool IsValid(std::string* why) const;
};

struct RecordingReport {
  std::string name;
  std::string group;
  long frames = 0;
  double duration_ms = 0.0;
  long clamped_frames = 0;
};

struct CorpusReport {
  std::vector<RecordingReport> recordings;
  long frames = 0;
  long clamped_frames = 0;
};

// Called after every frame: recording index, recording count, frames done and total of
// that recording.
using CorpusProgress = std::function<void(size_t recording, size_t recordings, long done, long total)>;

// Renders every recording into out_dir (created if missing) and writes the manifest last.
// Throws std::invalid_argument for bad options, an invalid model or an empty list; a
// failure inside one recording (speech, a viseme the model lacks, I/O) is rethrown as a
// std::runtime_error naming the recording, with the cause nested.
CorpusReport RenderCorpus(const std::vector<CorpusRecording>& recordings,
                          const model::VisemeModel& model, const CorpusOptions& options,
                          const std::string& out_dir, const CorpusProgress& progress = {});

}  // namespace dvm::render
