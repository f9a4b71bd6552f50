#include "pair_corpus.h"

#include <filesystem>
#include <random>

#include "io/atomic_file.h"
#include "io/curve_csv.h"
#include "io/labels.h"
#include "io/model_json.h"
#include "model/pinyin.h"
#include "model/synthesis.h"

namespace dvm::pipeline::testing {

PairCorpus WritePairCorpus(const model::VisemeModel& reference, const std::vector<std::string>& lines,
                           const std::string& dir, unsigned seed, double mw0_px) {
  std::filesystem::create_directories(dir);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PairCorpus corpus;
  for (size_t k = 0; k < lines.size(); ++k) {
    model::SyllableTiming timing;
    timing.lead_ms = 300.0 + 150.0 * unit(random);
    timing.tail_ms = 300.0 + 150.0 * unit(random);
    timing.syllable_ms = 220.0 + 140.0 * unit(random);
    timing.pause_ms = 200.0 + 150.0 * unit(random);
    timing.initial_fraction = 0.25 + 0.1 * unit(random);
    const model::Timeline timeline = model::LayOutSyllables(model::ParsePinyinList(lines[k]), timing);
    std::vector<double> times;
    for (double t = 0.0; t <= model::TimelineEndMs(timeline) + 1e-9; t += 40.0) times.push_back(t);
    const model::Curves curves = model::Synthesize(reference, timeline, times);
    io::Track track;
    track.parameters = curves.parameters;
    for (size_t i = 0; i < times.size(); ++i) {
      io::TrackFrame f;
      f.frame = static_cast<long>(i);
      f.time_ms = times[i];
      for (size_t p = 0; p < curves.parameters.size(); ++p) f.values.push_back(curves.values[p][i] * mw0_px);
      track.frames.push_back(f);
    }
    std::string name = "rec" + std::to_string(k);
    for (char c : lines[k]) name += c == ' ' ? '_' : c;
    io::WriteTrack(dir + "/" + name + ".track.csv", track);
    io::WriteLabels(dir + "/" + name + ".TextGrid", timeline);
    corpus.manifest_text += name + ".track.csv|" + name + ".TextGrid\t" + lines[k] + "\n";
    corpus.names.push_back(name);
  }
  corpus.manifest_path = dir + "/manifest.tsv";
  io::WriteFileAtomically(corpus.manifest_path, corpus.manifest_text);
  return corpus;
}

model::VisemeModel SampleReferenceModel() {
  return io::ReadModel(std::string(DVM_SOURCE_DIR) + "/samples/corpus/reference_model.json");
}

}  // namespace dvm::pipeline::testing
