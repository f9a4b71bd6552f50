#include "synthetic_corpus.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "model/pinyin.h"
#include "model/synthesis.h"

namespace dvm::fit::testing {
namespace {

double Uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

bool IsFinal(const std::string& viseme) {
  const auto& f = model::FinalVisemes();
  return std::find(f.begin(), f.end(), viseme) != f.end();
}

}  // namespace

model::VisemeModel ReferenceModel(uint32_t seed) {
  std::mt19937 rng(seed);
  model::VisemeModel m = model::DefaultModel();
  m.exponent_c = Uniform(rng, 1.10, 1.25);
  const double rescale = std::pow(100.0, 1.0 - m.exponent_c);
  for (auto& [name, entry] : m.visemes) {
    const double alpha = IsFinal(name) ? 1.0 : Uniform(rng, 0.7, 1.4);
    const double offset = Uniform(rng, -20.0, 20.0);
    for (auto& [parameter, d] : entry.parameters) {
      d.alpha *= alpha;
      d.theta_before *= rescale * Uniform(rng, 0.75, 1.35);
      d.theta_after *= rescale * Uniform(rng, 0.75, 1.35);
      d.offset_ms = offset + Uniform(rng, -5.0, 5.0);
      d.target = std::max(0.0, d.target + Uniform(rng, -0.04, 0.04));
    }
  }
  for (auto& [parameter, s] : m.silence) {
    s.left.theta *= rescale * Uniform(rng, 0.75, 1.3);
    s.right.theta *= rescale * Uniform(rng, 0.75, 1.3);
    s.left.offset_ms += Uniform(rng, -25.0, 25.0);
    s.right.offset_ms += Uniform(rng, -25.0, 25.0);
    s.right.alpha *= Uniform(rng, 0.8, 1.25);
  }
  for (model::ClosureRule& rule : m.closure) {
    rule.ratio = Uniform(rng, 20.0, 40.0);
    rule.window_ms = Uniform(rng, 30.0, 55.0);
  }
  return m;
}

std::vector<SyntheticRecording> MakeSyntheticRecordings(const model::VisemeModel& reference,
                                                        const std::vector<std::string>& lines,
                                                        const SyntheticOptions& options) {
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<SyntheticRecording> out;
  for (size_t k = 0; k < lines.size(); ++k) {
    SyntheticRecording r;
    r.pinyin = lines[k];
    r.name = "rec" + std::to_string(k);
    const std::vector<model::PinyinSyllable> syllables = model::ParsePinyinList(lines[k]);
    double t = Uniform(rng, 250.0, 450.0);
    for (size_t s = 0; s < syllables.size(); ++s) {
      if (s > 0) t += Uniform(rng, 150.0, 400.0);
      const double end = t + Uniform(rng, 200.0, 380.0);
      r.timeline.syllables.push_back({t, end, syllables[s].written});
      for (model::Phone& p :
           model::SyllablePhones(syllables[s], t, end, Uniform(rng, 0.25, 0.4))) {
        r.timeline.phones.push_back(p);
      }
      t = end;
    }
    const double duration = t + Uniform(rng, 250.0, 450.0);
    const double step = 1000.0 / options.fps;
    const std::vector<double> times = model::RegularTimes(0.0, duration, step);
    r.truth = model::Synthesize(reference, r.timeline, times);

    r.track.parameters = reference.parameters;
    for (size_t i = 0; i < times.size(); ++i) {
      io::TrackFrame f;
      f.frame = static_cast<long>(i);
      f.time_ms = times[i];
      f.ok = Uniform(rng, 0.0, 1.0) >= options.lost_share;
      const bool glitch = f.ok && Uniform(rng, 0.0, 1.0) < options.glitch_share;
      const double jump = (Uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0) * Uniform(rng, 0.2, 0.4);
      for (size_t p = 0; p < r.truth.parameters.size(); ++p) {
        double v = r.truth.values[p][i] + options.noise_mw * noise(rng);
        if (glitch) v += jump;
        if (!f.ok) v = Uniform(rng, 0.0, 2.0);  // whatever a lost tracker reports
        f.values.push_back(v * options.mw0_px);
      }
      f.confidence = f.ok ? 0.9 : 0.1;
      r.track.frames.push_back(f);
    }
    out.push_back(std::move(r));
  }
  return out;
}

Corpus ToCorpus(const std::vector<SyntheticRecording>& recordings,
                const std::vector<std::string>& parameters) {
  Corpus corpus;
  corpus.parameters = parameters;
  for (const SyntheticRecording& r : recordings) {
    corpus.recordings.push_back(MakeRecording(r.name, r.track, r.timeline, parameters));
  }
  return corpus;
}

std::vector<std::string> FinalLines() {
  return {"a1", "o1", "e4", "yi1", "wu3", "yu2", "er2"};
}

std::vector<std::string> ConsonantVowelLines() {
  return {"ba1", "bu4", "pa1", "pi2", "ma1", "mu4", "fa1", "fu2", "da1", "du4", "ta1",
          "ti2", "na1", "nu3", "la1", "lv4", "ga1", "gu1", "ka1", "ku4", "ha1", "hu2",
          "ji1", "ju4", "qi1", "qu2", "xi1", "xu3", "zha1", "zhi1", "cha2", "chi1", "sha1",
          "shi4", "re4", "ri4", "za1", "zi4", "ca1", "ci2", "sa1", "si1"};
}

std::vector<std::string> Repeat(const std::vector<std::string>& lines, int copies) {
  std::vector<std::string> out;
  for (int c = 0; c < copies; ++c) out.insert(out.end(), lines.begin(), lines.end());
  return out;
}

double TruthRmse(const model::VisemeModel& model, const std::vector<SyntheticRecording>& recordings) {
  double sum = 0.0;
  long count = 0;
  for (const SyntheticRecording& r : recordings) {
    const model::Curves c = model::Synthesize(model, r.timeline, r.truth.times_ms);
    for (size_t p = 0; p < c.values.size(); ++p) {
      for (size_t i = 0; i < c.values[p].size(); ++i) {
        const double d = c.values[p][i] - r.truth.values[p][i];
        sum += d * d;
        ++count;
      }
    }
  }
  return std::sqrt(sum / static_cast<double>(count));
}

}  // namespace dvm::fit::testing
