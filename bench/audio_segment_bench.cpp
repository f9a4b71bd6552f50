// Syllable segmentation benchmark: dvm's EnergySegmenter against Praat's "To TextGrid
// (silences)" on utterances built from real isolated Mandarin syllables (gcin-voice, two
// speakers): 3–12 syllables, pauses of 80–600 ms, white and speech-shaped noise at SNR 30,
// 20 and 10 dB. Truth: each syllable's sound in its clean isolated file (syllable_corpus.h).
//
//   bench_audio_segment [--utterances 200] [--tune-utterances 20] [--seed 1]
//                       [--work /tmp/dvm-bench-audio] [--skip-praat]
//
// Praat is tuned first, fairly, for each SNR on a separate corpus (seed + 1000, both noise
// kinds at that SNR): minimum pitch, time step and silence threshold, then minimum silent
// and sounding durations around the best (TunePraat); the best setting for an SNR (most
// utterances with the right count, then smallest median + p95 boundary error) is run on
// that SNR's test files. dvm runs with its defaults, without transcripts. Both programs
// read the same WAV files in the same run. Speed is audio duration over processing time,
// one thread: dvm's on the thread's CPU clock and on the wall clock, Praat's from its own
// stopwatch around "Read from file" + "To TextGrid (silences)" (start-up excluded) and as
// the whole process's CPU time.

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "audio/energy_segmenter.h"
#include "audio/syllable_corpus.h"

namespace {

namespace audio = dvm::audio;
namespace fs = std::filesystem;

struct Condition {
  audio::NoiseKind kind;
  double snr_db;
  std::string name;
};

struct Interval {
  double start_ms, end_ms;
};
using Intervals = std::vector<Interval>;

struct Utterance {
  Intervals truth;
  double duration_ms = 0.0;
  std::vector<std::string> wav_by_condition;
};

struct Corpus {
  std::vector<Condition> conditions;
  std::vector<Utterance> utterances;
};

struct Stats {
  double count_accuracy = 0.0;  // fraction of utterances with the right count
  double median_ms = 0.0;
  double p95_ms = 0.0;
  size_t boundaries = 0;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// One-to-one matching by largest overlap; the onset and offset errors of matched pairs.
struct Miss {
  double error_ms;
  size_t utterance;
  Interval truth, found;
};

void BoundaryErrors(const Intervals& truth, const Intervals& found, std::vector<double>& errors,
                    std::vector<Miss>* misses = nullptr, size_t utterance = 0) {
  struct Pair {
    double overlap;
    size_t t, f;
  };
  std::vector<Pair> pairs;
  for (size_t t = 0; t < truth.size(); ++t) {
    for (size_t f = 0; f < found.size(); ++f) {
      const double o = std::min(truth[t].end_ms, found[f].end_ms) -
                       std::max(truth[t].start_ms, found[f].start_ms);
      if (o > 0) pairs.push_back({o, t, f});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.overlap > b.overlap; });
  std::vector<bool> used_t(truth.size()), used_f(found.size());
  for (const Pair& p : pairs) {
    if (used_t[p.t] || used_f[p.f]) continue;
    used_t[p.t] = used_f[p.f] = true;
    errors.push_back(std::fabs(found[p.f].start_ms - truth[p.t].start_ms));
    errors.push_back(std::fabs(found[p.f].end_ms - truth[p.t].end_ms));
    if (misses) {
      misses->push_back({std::max(errors.end()[-1], errors.end()[-2]), utterance, truth[p.t], found[p.f]});
    }
  }
}

Stats Evaluate(const std::vector<const Intervals*>& truth, const std::vector<Intervals>& found,
               std::vector<Miss>* misses = nullptr) {
  Stats s;
  std::vector<double> errors;
  size_t right = 0;
  for (size_t u = 0; u < truth.size(); ++u) {
    right += truth[u]->size() == found[u].size();
    BoundaryErrors(*truth[u], found[u], errors, misses, u);
    if (misses && truth[u]->size() != found[u].size()) {
      misses->push_back({1e9, u, {static_cast<double>(truth[u]->size()), 0}, {static_cast<double>(found[u].size()), 0}});
    }
  }
  s.count_accuracy = truth.empty() ? 0.0 : static_cast<double>(right) / static_cast<double>(truth.size());
  s.median_ms = Quantile(errors, 0.5);
  s.p95_ms = Quantile(errors, 0.95);
  s.boundaries = errors.size();
  return s;
}

bool Progress() { return isatty(STDERR_FILENO) == 1; }

// Builds `count` utterances, writes one WAV per condition under `folder`.
// Three of gcin-voice's recordings (ㄏㄡ2, ㄏㄡ3, ㄏㄡ4 of speaker 5) are near silence,
// 35-40 dB below the rest: files more than 25 dB below the pool's median peak are left out.
Corpus BuildCorpus(const std::vector<audio::IsolatedSyllable>& pool, size_t count, unsigned seed,
                   const std::vector<Condition>& conditions, const std::string& folder,
                   std::map<std::string, audio::AudioClip>& cache,
                   const std::vector<double>& shaping, double median_peak_db) {
  std::map<std::string, std::vector<const audio::IsolatedSyllable*>> by_speaker;
  for (const auto& item : pool) by_speaker[item.speaker].push_back(&item);
  std::vector<std::string> speakers;
  for (const auto& [name, items] : by_speaker) speakers.push_back(name);

  std::mt19937 rng(seed);
  Corpus corpus;
  corpus.conditions = conditions;
  for (const Condition& c : conditions) fs::create_directories(folder + "/" + c.name);
  for (size_t u = 0; u < count; ++u) {
    if (Progress()) std::cerr << "\rcorpus " << folder << ": " << u + 1 << "/" << count << std::flush;
    const auto& items = by_speaker[speakers[std::uniform_int_distribution<size_t>(0, speakers.size() - 1)(rng)]];
    const size_t n = std::uniform_int_distribution<size_t>(3, 12)(rng);
    std::vector<const audio::AudioClip*> clips;
    std::vector<double> pauses;
    while (clips.size() < n) {
      const auto* item = items[std::uniform_int_distribution<size_t>(0, items.size() - 1)(rng)];
      auto it = cache.find(item->path);
      if (it == cache.end()) it = cache.emplace(item->path, audio::ReadAudio(item->path)).first;
      if (audio::MeasureSoundExtent(it->second).peak_db < median_peak_db - 25.0) continue;
      clips.push_back(&it->second);
      if (clips.size() > 1) pauses.push_back(std::uniform_real_distribution<double>(80.0, 600.0)(rng));
    }
    const audio::MixedUtterance clean = audio::MixUtterance(clips, pauses, {}, {});
    Utterance utterance;
    for (const auto& t : clean.truth) utterance.truth.push_back({t.start_ms, t.end_ms});
    utterance.duration_ms = clean.clip.DurationMs();
    {
      char name[48];
      std::snprintf(name, sizeof(name), "/u%04zu.truth.txt", u);
      std::ofstream truth_file(folder + name);  // Audacity labels, seconds
      for (const auto& t : utterance.truth) {
        truth_file << t.start_ms / 1000.0 << '\t' << t.end_ms / 1000.0 << "\tsyl\n";
      }
    }
    for (const Condition& c : conditions) {
      audio::MixedUtterance noisy = clean;
      audio::AddNoise(noisy, c.snr_db, c.kind, shaping, rng);
      float peak = 0.0f;
      for (float v : noisy.clip.samples) peak = std::max(peak, std::fabs(v));
      for (float& v : noisy.clip.samples) v *= 0.9f / peak;
      char name[48];
      std::snprintf(name, sizeof(name), "/u%04zu.wav", u);
      const std::string path = folder + "/" + c.name + name;
      audio::WriteWav(path, noisy.clip);
      utterance.wav_by_condition.push_back(path);
    }
    corpus.utterances.push_back(std::move(utterance));
  }
  if (Progress()) std::cerr << "\n";
  return corpus;
}

double ChildCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// CPU time of the calling thread: what one core spent, whatever else the machine runs.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct DvmRun {
  std::vector<Intervals> found;  // by utterance
  double audio_ms = 0.0;
  double seconds = 0.0;           // read + features + segmentation, wall clock
  double segment_seconds = 0.0;   // features + segmentation only, wall clock
  double cpu_seconds = 0.0;       // the same two on the thread's CPU clock
  double segment_cpu_seconds = 0.0;
};

DvmRun RunDvm(const Corpus& corpus, size_t condition) {
  const audio::EnergySegmenter segmenter;
  DvmRun run;
  using Clock = std::chrono::steady_clock;
  for (const Utterance& u : corpus.utterances) {
    const auto t0 = Clock::now();
    const double c0 = ThreadCpuSeconds();
    const audio::AudioClip clip = audio::ReadAudio(u.wav_by_condition[condition]);
    const auto t1 = Clock::now();
    const double c1 = ThreadCpuSeconds();
    const audio::Segmentation s = segmenter.Segment(clip);
    const auto t2 = Clock::now();
    const double c2 = ThreadCpuSeconds();
    run.seconds += std::chrono::duration<double>(t2 - t0).count();
    run.segment_seconds += std::chrono::duration<double>(t2 - t1).count();
    run.cpu_seconds += c2 - c0;
    run.segment_cpu_seconds += c2 - c1;
    run.audio_ms += clip.DurationMs();
    Intervals found;
    for (const auto& cut : s.syllables) found.push_back({cut.start_ms, cut.end_ms});
    run.found.push_back(std::move(found));
  }
  return run;
}

struct PraatSetting {
  double min_pitch_hz, time_step_s, threshold_db, min_silent_s, min_sounding_s;
  std::string Describe() const {
    std::ostringstream out;
    out << "minimum pitch " << min_pitch_hz << " Hz, time step " << time_step_s
        << " s, silence threshold " << threshold_db << " dB, minimum silent " << min_silent_s
        << " s, minimum sounding " << min_sounding_s << " s";
    return out.str();
  }
};

const char* kPraatScript = R"(form Silences
  text list_file
  text settings_file
  text out_file
endform
files = Read Strings from raw text file: list_file$
nfiles = Get number of strings
settings = Read Table from tab-separated file: settings_file$
nsettings = Get number of rows
writeFile: out_file$, ""
for s to nsettings
  selectObject: settings
  pitch = Get value: s, "pitch"
  threshold = Get value: s, "threshold"
  silent = Get value: s, "silent"
  sounding = Get value: s, "sounding"
  step = Get value: s, "step"
  out$ = ""
  for f to nfiles
    selectObject: files
    file$ = Get string: f
    stopwatch
    sound = Read from file: file$
    grid = To TextGrid (silences): pitch, step, threshold, silent, sounding, "silent", "sounding"
    n = Get number of intervals: 1
    line$ = ""
    for i to n
      label$ = Get label of interval: 1, i
      if label$ = "sounding"
        a = Get start time of interval: 1, i
        b = Get end time of interval: 1, i
        line$ = line$ + "I" + tab$ + string$(s) + tab$ + string$(f) + tab$ + fixed$(a, 5) + tab$ + fixed$(b, 5) + newline$
      endif
    endfor
    elapsed = stopwatch
    out$ = out$ + line$ + "T" + tab$ + string$(s) + tab$ + string$(f) + tab$ + fixed$(elapsed, 6) + newline$
    removeObject: sound, grid
  endfor
  appendFile: out_file$, out$
endfor
)";

struct PraatRun {
  std::vector<std::vector<Intervals>> found;  // [setting][file]
  std::vector<double> seconds;                // [setting], Praat's own stopwatch
  double process_cpu_seconds = 0.0;           // the whole praat process, start-up included
};

PraatRun RunPraat(const std::string& work, const std::vector<std::string>& files,
                  const std::vector<PraatSetting>& settings, const std::string& tag) {
  const std::string script = work + "/silences.praat";
  const std::string list = work + "/" + tag + ".files.txt";
  const std::string table = work + "/" + tag + ".settings.tsv";
  const std::string out = work + "/" + tag + ".praat-out.tsv";
  std::ofstream(script) << kPraatScript;
  {
    std::ofstream l(list);
    for (const auto& f : files) l << fs::absolute(f).string() << "\n";
    std::ofstream t(table);
    t << "pitch\tstep\tthreshold\tsilent\tsounding\n";
    for (const auto& s : settings) {
      t << s.min_pitch_hz << '\t' << s.time_step_s << '\t' << s.threshold_db << '\t' << s.min_silent_s
        << '\t' << s.min_sounding_s << '\n';
    }
  }
  const std::string command = "praat --run '" + script + "' '" + list + "' '" + table + "' '" + out + "'";
  const double cpu_before = ChildCpuSeconds();
  if (std::system(command.c_str()) != 0) throw std::runtime_error("praat failed: " + command);
  PraatRun run;
  run.process_cpu_seconds = ChildCpuSeconds() - cpu_before;
  run.found.assign(settings.size(), std::vector<Intervals>(files.size()));
  run.seconds.assign(settings.size(), 0.0);
  std::ifstream in(out);
  std::string kind;
  size_t s, f;
  while (in >> kind >> s >> f) {
    if (kind == "I") {
      double a, b;
      in >> a >> b;
      run.found[s - 1][f - 1].push_back({1000.0 * a, 1000.0 * b});
    } else {
      double t;
      in >> t;
      run.seconds[s - 1] += t;
    }
  }
  return run;
}

// Praat's best setting for a tuning corpus, found in two stages: (1) minimum pitch, time
// step (0 = Praat's automatic one, or 1 ms) and silence threshold; (2) around the best of
// those, the minimum silent and sounding durations and a finer threshold. Best: most
// utterances with the right count, then smallest median + p95 boundary error.
bool Better(const Stats& a, const Stats& b) {
  if (a.count_accuracy != b.count_accuracy) return a.count_accuracy > b.count_accuracy;
  return a.median_ms + a.p95_ms < b.median_ms + b.p95_ms;
}

std::pair<PraatSetting, Stats> TunePraat(const std::string& work, const std::vector<std::string>& files,
                                         const std::vector<const Intervals*>& truth, const std::string& tag) {
  std::vector<PraatSetting> grid;
  for (double pitch : {100.0, 200.0}) {
    for (double step : {0.0, 0.001}) {
      for (double threshold = -17.5; threshold >= -35.0; threshold -= 2.5) {
        grid.push_back({pitch, step, threshold, 0.05, 0.08});
      }
    }
  }
  PraatSetting best = grid[0];
  Stats best_stats;
  bool have = false;
  for (int stage = 0; stage < 2; ++stage) {
    if (stage == 1) {
      grid.clear();
      for (double silent : {0.03, 0.05, 0.07, 0.1}) {
        for (double sounding : {0.05, 0.08, 0.12}) {
          grid.push_back({best.min_pitch_hz, best.time_step_s, best.threshold_db, silent, sounding});
        }
      }
      for (double delta : {-1.25, 1.25}) {
        grid.push_back({best.min_pitch_hz, best.time_step_s, best.threshold_db + delta, best.min_silent_s,
                        best.min_sounding_s});
      }
    }
    if (Progress()) std::cerr << "tuning Praat (" << tag << ", stage " << stage + 1 << "): " << grid.size()
                              << " settings x " << files.size() << " files\n";
    const PraatRun run = RunPraat(work, files, grid, tag + "-stage" + std::to_string(stage + 1));
    for (size_t i = 0; i < grid.size(); ++i) {
      const Stats st = Evaluate(truth, run.found[i]);
      if (!have || Better(st, best_stats)) {
        best = grid[i];
        best_stats = st;
        have = true;
      }
    }
  }
  return {best, best_stats};
}

std::string Percent(double f) {
  char b[16];
  std::snprintf(b, sizeof(b), "%.1f %%", 100.0 * f);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  size_t utterances = 200, tune_utterances = 20;
  unsigned seed = 1;
  std::string work = "/tmp/dvm-bench-audio", root = "/usr/share/gcin-voice/ogg";
  bool skip_praat = false;
  size_t worst = 0;
  CLI::App app{"dvm syllable segmentation against Praat on a gcin-voice corpus"};
  app.add_option("--utterances", utterances, "test utterances per condition")->capture_default_str();
  app.add_option("--tune-utterances", tune_utterances, "utterances per condition to tune Praat on")
      ->capture_default_str();
  app.add_option("--seed", seed, "test corpus seed (tuning uses seed + 1000)")->capture_default_str();
  app.add_option("--work", work, "folder for the corpus WAVs")->capture_default_str();
  app.add_option("--gcin", root, "gcin-voice ogg folder")->capture_default_str();
  app.add_flag("--skip-praat", skip_praat, "dvm only");
  app.add_option("--worst", worst, "list dvm's worst boundaries per condition (to stderr)");
  CLI11_PARSE(app, argc, argv);

  try {
    const auto pool = audio::FindIsolatedSyllables(root);
    if (pool.empty()) throw std::runtime_error("no isolated syllables under '" + root + "'");
    std::map<std::string, audio::AudioClip> cache;
    // The speech-shaped noise follows the long-term spectrum of a fixed sample of the pool.
    std::vector<const audio::AudioClip*> sample;
    for (size_t i = 0; i < pool.size(); i += 10) {
      sample.push_back(&cache.emplace(pool[i].path, audio::ReadAudio(pool[i].path)).first->second);
    }
    const std::vector<double> shaping = audio::SpeechShapingFilter(sample, 16);
    std::vector<double> peaks;
    for (const audio::AudioClip* clip : sample) peaks.push_back(audio::MeasureSoundExtent(*clip).peak_db);
    std::nth_element(peaks.begin(), peaks.begin() + static_cast<long>(peaks.size() / 2), peaks.end());
    const double median_peak_db = peaks[peaks.size() / 2];
    const std::vector<Condition> conditions = {
        {audio::NoiseKind::kWhite, 30, "white-30dB"},  {audio::NoiseKind::kWhite, 20, "white-20dB"},
        {audio::NoiseKind::kWhite, 10, "white-10dB"},  {audio::NoiseKind::kSpeechShaped, 30, "speech-30dB"},
        {audio::NoiseKind::kSpeechShaped, 20, "speech-20dB"}, {audio::NoiseKind::kSpeechShaped, 10, "speech-10dB"}};
    const Corpus test = BuildCorpus(pool, utterances, seed, conditions, work + "/test", cache, shaping, median_peak_db);

    // Praat is tuned for each SNR on its own corpus (seed + 1000, white and speech-shaped
    // noise at that SNR): the threshold it needs depends on the noise, dvm's does not.
    std::map<double, PraatSetting> best_praat;
    if (!skip_praat) {
      const Corpus tune = BuildCorpus(pool, tune_utterances, seed + 1000, conditions, work + "/tune", cache,
                                      shaping, median_peak_db);
      for (double snr : {30.0, 20.0, 10.0}) {
        std::vector<std::string> files;
        std::vector<const Intervals*> truth;
        for (size_t c = 0; c < conditions.size(); ++c) {
          if (conditions[c].snr_db != snr) continue;
          for (const auto& u : tune.utterances) {
            files.push_back(u.wav_by_condition[c]);
            truth.push_back(&u.truth);
          }
        }
        char tag[32];
        std::snprintf(tag, sizeof(tag), "tune-%.0fdB", snr);
        const auto [setting, stats] = TunePraat(work, files, truth, tag);
        best_praat[snr] = setting;
        std::printf("Praat at SNR %.0f dB (tuned on seed %u, %zu files): %s; tuning corpus: count %s, "
                    "median %.1f ms, p95 %.1f ms\n",
                    snr, seed + 1000, files.size(), setting.Describe().c_str(),
                    Percent(stats.count_accuracy).c_str(), stats.median_ms, stats.p95_ms);
      }
    }

    std::printf("corpus: %zu utterances per condition (seed %u), 3-12 syllables from gcin-voice, pauses 80-600 ms\n",
                utterances, seed);
    std::printf("\n%-12s | %-17s | %-19s | %-19s\n", "condition", "count right", "boundary median", "boundary p95");
    std::printf("%-12s | %8s %8s | %9s %9s | %9s %9s\n", "", "dvm", "Praat", "dvm", "Praat", "dvm", "Praat");
    double dvm_audio_ms = 0, dvm_seconds = 0, dvm_segment_seconds = 0, dvm_cpu = 0, dvm_segment_cpu = 0;
    double praat_seconds = 0, praat_process_cpu = 0;
    for (size_t c = 0; c < conditions.size(); ++c) {
      std::vector<const Intervals*> truth;
      std::vector<std::string> files;
      for (const auto& u : test.utterances) {
        truth.push_back(&u.truth);
        files.push_back(u.wav_by_condition[c]);
      }
      const DvmRun d = RunDvm(test, c);
      dvm_audio_ms += d.audio_ms;
      dvm_seconds += d.seconds;
      dvm_segment_seconds += d.segment_seconds;
      dvm_cpu += d.cpu_seconds;
      dvm_segment_cpu += d.segment_cpu_seconds;
      std::vector<Miss> misses;
      const Stats ds = Evaluate(truth, d.found, &misses);
      std::sort(misses.begin(), misses.end(), [](const Miss& a, const Miss& b) { return a.error_ms > b.error_ms; });
      for (size_t i = 0; i < std::min(worst, misses.size()); ++i) {
        const Miss& m = misses[i];
        if (m.error_ms >= 1e9) {
          std::fprintf(stderr, "%s u%04zu: %g syllables, found %g\n", conditions[c].name.c_str(), m.utterance,
                       m.truth.start_ms, m.found.start_ms);
        } else {
          std::fprintf(stderr, "%s u%04zu: truth %.0f-%.0f found %.0f-%.0f\n", conditions[c].name.c_str(),
                       m.utterance, m.truth.start_ms, m.truth.end_ms, m.found.start_ms, m.found.end_ms);
        }
      }
      Stats ps{NAN, NAN, NAN, 0};
      if (!skip_praat) {
        const PraatRun p = RunPraat(work, files, {best_praat.at(conditions[c].snr_db)}, "test-" + conditions[c].name);
        ps = Evaluate(truth, p.found[0]);
        praat_seconds += p.seconds[0];
        praat_process_cpu += p.process_cpu_seconds;
      }
      std::printf("%-12s | %8s %8s | %6.1f ms %6.1f ms | %6.1f ms %6.1f ms\n", conditions[c].name.c_str(),
                  Percent(ds.count_accuracy).c_str(), Percent(ps.count_accuracy).c_str(), ds.median_ms,
                  ps.median_ms, ds.p95_ms, ps.p95_ms);
    }
    const double audio_s = dvm_audio_ms / 1000.0;
    std::printf("\nspeed, %.0f s of 44.1 kHz 16-bit WAV, one thread (x real time; CPU = the thread's own\n"
                "CPU clock, unaffected by other programs sharing the core; wall = elapsed):\n", audio_s);
    std::printf("  dvm   features + segmentation:        %8.0f CPU %8.0f wall\n", audio_s / dvm_segment_cpu,
                audio_s / dvm_segment_seconds);
    std::printf("  dvm   read + features + segmentation: %8.0f CPU %8.0f wall\n", audio_s / dvm_cpu,
                audio_s / dvm_seconds);
    if (!skip_praat) {
      std::printf("  Praat read + To TextGrid (silences):           %8.0f wall (Praat's stopwatch)\n",
                  audio_s / praat_seconds);
      std::printf("  Praat whole process (start-up included): %8.0f CPU\n", audio_s / praat_process_cpu);
    }
  } catch (const std::exception& e) {
    std::cerr << "bench_audio_segment: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
