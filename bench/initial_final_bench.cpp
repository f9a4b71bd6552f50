// Initial/final boundary benchmark on espeak-ng syllables (voice cmn-latn-pinyin), whose
// phoneme events give the true time the initial (声母) gives way to the final (韵母).
//
//   bench_initial_final [--snr 20] [--per-utterance 10]
//
// Every legal syllable of (each initial) × (a i u e ao ou an eng) × tone 1–4 cycling is
// spoken with pauses of 400 ms, in utterances of --per-utterance syllables; dvm segments
// each utterance with its transcript and its initial/final boundary (SyllableCut::
// final_start_ms) is compared with espeak's. Prints the median and 95th percentile error,
// overall and per initial, for the clean audio and with white noise at --snr dB.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "audio/energy_segmenter.h"
#include "model/pinyin.h"
#include "speech/espeak_synthesizer.h"

namespace {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

std::vector<dvm::model::PinyinSyllable> SyllableList() {
  std::vector<dvm::model::PinyinSyllable> list;
  int tone = 0;
  for (const std::string& initial : dvm::model::InitialVisemes()) {
    for (const char* final : {"a", "i", "u", "e", "ao", "ou", "an", "eng"}) {
      try {
        list.push_back(dvm::model::ParsePinyin(initial + final + std::to_string(1 + tone % 4)));
        ++tone;
      } catch (const std::invalid_argument&) {
        // not a syllable of Mandarin (e.g. "bi" is, "fi" is not)
      }
    }
  }
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  double snr_db = 20.0;
  size_t per_utterance = 10;
  CLI::App app{"dvm initial/final boundaries against espeak-ng's phoneme events"};
  app.add_option("--snr", snr_db, "white noise for the second run, dB below the speech")->capture_default_str();
  app.add_option("--per-utterance", per_utterance, "syllables per utterance")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const auto syllables = SyllableList();
    std::map<std::string, std::vector<double>> by_initial[2];
    std::vector<double> errors[2];
    size_t count_errors = 0, utterances = 0;
    std::mt19937 rng(5);
    const dvm::audio::EnergySegmenter segmenter;
    for (size_t first = 0; first < syllables.size(); first += per_utterance) {
      const std::vector<dvm::model::PinyinSyllable> part(
          syllables.begin() + static_cast<long>(first),
          syllables.begin() + static_cast<long>(std::min(syllables.size(), first + per_utterance)));
      const dvm::speech::SpokenUtterance spoken = dvm::speech::SpeakSyllables(part, {});
      ++utterances;
      for (int noisy = 0; noisy < 2; ++noisy) {
        dvm::audio::AudioClip clip;
        clip.samples = spoken.samples;
        clip.sample_rate_hz = spoken.sample_rate_hz;
        clip.source_name = "espeak utterance " + std::to_string(utterances);
        if (noisy == 1) {
          double power = 0.0;
          size_t n = 0;
          for (const auto& s : spoken.syllables) {
            for (auto i = static_cast<size_t>(s.start_ms * clip.sample_rate_hz / 1000);
                 i < static_cast<size_t>(s.end_ms * clip.sample_rate_hz / 1000) && i < clip.samples.size(); ++i, ++n) {
              power += double(clip.samples[i]) * clip.samples[i];
            }
          }
          std::normal_distribution<double> gauss(0.0, std::sqrt(power / n / std::pow(10.0, snr_db / 10.0)));
          for (float& v : clip.samples) v += static_cast<float>(gauss(rng));
        }
        const dvm::audio::Segmentation s = segmenter.Segment(clip, part);
        for (size_t i = 0; i < part.size(); ++i) {
          const auto& truth = spoken.syllables[i];
          const auto& cut = s.syllables[i];
          // A syllable cut in the wrong place says nothing about its initial.
          if (std::fabs(cut.start_ms - truth.start_ms) > 100.0 || std::fabs(cut.end_ms - truth.end_ms) > 150.0) {
            count_errors += noisy == 0;
            continue;
          }
          const double e = std::fabs(cut.final_start_ms - truth.initial_end_ms);
          errors[noisy].push_back(e);
          if (std::getenv("DVM_BENCH_VERBOSE")) std::fprintf(stderr, "%s %d start %.0f/%.0f final %.0f/%.0f end %.0f/%.0f\n", part[i].written.c_str(), noisy, cut.start_ms, truth.start_ms, cut.final_start_ms, truth.initial_end_ms, cut.end_ms, truth.end_ms);
          by_initial[noisy][part[i].initial].push_back(e);
        }
      }
    }
    std::printf("espeak-ng cmn-latn-pinyin: %zu syllables with an initial in %zu utterances; "
                "%zu (clean) cut more than 100/150 ms off and left out\n\n",
                syllables.size(), utterances, count_errors);
    std::printf("%-8s | %-21s | %-21s\n", "initial", "clean", "white noise");
    std::printf("%-8s | %9s %9s | %9s %9s   (SNR %.0f dB)\n", "", "median", "p95", "median", "p95", snr_db);
    for (const auto& [initial, e] : by_initial[0]) {
      const auto& n = by_initial[1][initial];
      std::printf("%-8s | %6.1f ms %6.1f ms | %6.1f ms %6.1f ms\n", initial.c_str(), Quantile(e, 0.5),
                  Quantile(e, 0.95), Quantile(n, 0.5), Quantile(n, 0.95));
    }
    std::printf("%-8s | %6.1f ms %6.1f ms | %6.1f ms %6.1f ms\n", "all", Quantile(errors[0], 0.5),
                Quantile(errors[0], 0.95), Quantile(errors[1], 0.5), Quantile(errors[1], 0.95));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_initial_final: %s\n", e.what());
    return 1;
  }
  return 0;
}
