// Synthesis throughput: a 10-minute timeline of 3000 phones sampled at 100 fps for the 4
// default parameters (240 000 parameter samples), with the default model (c = 1) and with
// a trained-looking exponent c = 1.2. Target: under 20 ms (12 M samples/s) on one core,
// memory linear in the timeline.
//
//   build/bin/bench_synth [--repeats N]

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "model/pinyin.h"
#include "model/synthesis.h"

namespace {

using dvm::model::Timeline;

// Random syllable-like phones: an initial (40–90 ms) and a final (120–260 ms), a pause of
// 150–600 ms after one syllable in eight; cut at `phones` phones, then stretched so that
// the speech spans [300 ms, minutes − 300 ms].
Timeline MakeTimeline(size_t phones, double minutes, unsigned seed) {
  std::mt19937 rng(seed);
  const auto& initials = dvm::model::InitialVisemes();
  const auto& finals = dvm::model::FinalVisemes();
  std::uniform_real_distribution<double> initial_ms(40, 90), final_ms(120, 260), pause_ms(150, 600);
  Timeline t;
  double at = 300;
  while (t.phones.size() < phones) {
    const double a = initial_ms(rng), b = final_ms(rng);
    t.phones.push_back({at, at + a, initials[rng() % initials.size()]});
    if (t.phones.size() < phones) t.phones.push_back({at + a, at + a + b, finals[rng() % finals.size()]});
    at += a + b;
    if (rng() % 8 == 0) at += pause_ms(rng);
  }
  const double scale = (minutes * 60000.0 - 600.0) / (t.phones.back().end_ms - 300.0);
  for (auto& p : t.phones) {
    p.start_ms = 300.0 + (p.start_ms - 300.0) * scale;
    p.end_ms = 300.0 + (p.end_ms - 300.0) * scale;
  }
  return t;
}

long PeakRssKib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// CPU time of this thread: the figure that a busy machine does not inflate.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double BestSeconds(const dvm::model::VisemeModel& model, const Timeline& t,
                   const std::vector<double>& times, int repeats, double* checksum,
                   double* best_wall) {
  double best = 1e30;
  *best_wall = 1e30;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = ThreadCpuSeconds();
    const auto curves = dvm::model::Synthesize(model, t, times);
    const double s = ThreadCpuSeconds() - cpu_start;
    *best_wall = std::min(*best_wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    best = std::min(best, s);
    *checksum = 0;
    for (const auto& v : curves.values) for (double x : v) *checksum += x;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 7;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--repeats") == 0) repeats = std::max(1, std::atoi(argv[i + 1]));
  }
  std::printf("synthesis benchmark: 4 parameters at 100 fps, best of %d runs, one core (cpu: thread CPU time)\n", repeats);
  std::printf("%-28s %8s %8s %10s %10s %12s %14s\n", "case", "phones", "minutes", "cpu ms",
              "wall ms", "Msamples/s", "vs 20 ms target");
  for (double c : {1.0, 1.2}) {
    dvm::model::VisemeModel model = dvm::model::DefaultModel();
    model.exponent_c = c;
    if (c != 1.0) {
      // θ rescaled so dominance spans about the same time as with c = 1.
      for (auto& [name, entry] : model.visemes) {
        for (auto& [p, d] : entry.parameters) {
          d.theta_before /= std::pow(100.0, c - 1.0);
          d.theta_after /= std::pow(100.0, c - 1.0);
        }
      }
      for (auto& [p, s] : model.silence) {
        s.left.theta /= std::pow(100.0, c - 1.0);
        s.right.theta /= std::pow(100.0, c - 1.0);
      }
    }
    for (const auto& [phones, minutes] : {std::pair{1500u, 5.0}, std::pair{3000u, 10.0}}) {
      const Timeline t = MakeTimeline(phones, minutes, 7);
      const double end = minutes * 60000.0;
      const auto times = dvm::model::RegularTimes(0, end, 10.0);
      double checksum = 0, wall = 0;
      const double seconds = BestSeconds(model, t, times, repeats, &checksum, &wall);
      const double samples = static_cast<double>(times.size()) * 4;
      char name[64];
      std::snprintf(name, sizeof(name), "default model, c = %.1f", c);
      std::printf("%-28s %8u %8.2f %10.2f %10.2f %12.1f %13.2fx   (peak RSS %ld KiB, checksum %.6f)\n",
                  name, phones, end / 60000.0, seconds * 1e3, wall * 1e3, samples / seconds / 1e6,
                  0.020 / seconds, PeakRssKib(), checksum);
    }
  }
  return 0;
}
