#pragma once
// Corpora whose answer is known, made in code: curves from a reference model
// (model::Synthesize) along pinyin timelines with silence around, sampled at 25 fps,
// turned into pixel tracks with a known MW0, plus seeded noise, lost frames and glitches.
// Shared by the fit tests and bench_fit.

#include <cstdint>
#include <string>
#include <vector>

#include "fit/recording.h"
#include "io/curve_csv.h"
#include "model/timeline.h"
#include "model/viseme_model.h"

namespace dvm::fit::testing {

// The default model moved by seeded amounts: c in [1.10, 1.25] (θ rescaled so that decay
// over 100 ms stays plausible), targets ±0.04 MW0, θ ×0.75–1.35, peak offsets ±20 ms,
// initial α ×0.7–1.4, silence rates and offsets, closure C in [20, 40] and W in [30, 55] ms.
model::VisemeModel ReferenceModel(uint32_t seed);

struct SyntheticOptions {
  uint32_t seed = 1;
  double fps = 25.0;
  double mw0_px = 80.0;
  double noise_mw = 0.003;   // Gaussian, per frame and parameter
  double lost_share = 0.02;  // frames marked lost (and given garbage values)
  double glitch_share = 0.0; // valid frames whose values jump by ±0.2–0.4 MW0
};

struct SyntheticRecording {
  std::string name;
  std::string pinyin;
  model::Timeline timeline;
  io::Track track;               // px, with lost frames and noise
  model::Curves truth;           // noiseless, MW0, at the frame times
};

// One recording per line of `lines` (pinyin syllables separated by spaces), each with its
// own durations: syllables 200–380 ms, lead and tail silence 250–450 ms, pauses 150–400 ms.
std::vector<SyntheticRecording> MakeSyntheticRecordings(const model::VisemeModel& reference,
                                                        const std::vector<std::string>& lines,
                                                        const SyntheticOptions& options);

// The recordings as the fitter sees them (normalised by MakeRecording).
Corpus ToCorpus(const std::vector<SyntheticRecording>& recordings,
                const std::vector<std::string>& parameters);

// Single-shape finals alone, and initial + final syllables covering every initial twice.
std::vector<std::string> FinalLines();
std::vector<std::string> ConsonantVowelLines();
// `copies` of each line.
std::vector<std::string> Repeat(const std::vector<std::string>& lines, int copies);

// RMSE (MW0) between a model's curves and the truth curves over all frames and parameters.
double TruthRmse(const model::VisemeModel& model, const std::vector<SyntheticRecording>& recordings);

}  // namespace dvm::fit::testing
