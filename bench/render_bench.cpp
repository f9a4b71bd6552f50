// Rendering speed at 360×288 (GRID's frame size), one core: frames per second of the whole
// `dvm render` pipeline (draw, perturb, H.264 encode, MP4 mux to a file, truth CSV), for
// a GRID-sized (40 px) and a close-up (120 px) mouth, clean and with every perturbation
// (noise 2, blur 0.7 px, light drift 0.1, head motion). Also the parts on their own:
// drawing alone, and the baseline: encoding alone (the same frames, pre-drawn, through
// the same writer). Target: ≥ 200 frames/s end to end. The bench pins itself to the core
// it starts on, so OpenCV's worker threads cannot spread over others.
//
//   build/bin/bench_render [--frames N] [--dir /tmp]

#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "model/pinyin.h"
#include "model/synthesis.h"
#include "render/video_renderer.h"

extern "C" {
#include <libavutil/log.h>
}

namespace {

// The process is pinned to one core, so its CPU time is the time that core spent on the work
// (all threads, the encoder's included); unlike wall time it does not count what other
// processes on a busy machine took. Both are printed.
struct Stopwatch {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = CpuSeconds();

  static double CpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  double CpuElapsed() const { return CpuSeconds() - cpu; }
  double WallElapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  }
};

struct Case {
  const char* name;
  double mouth_width_px;
  bool perturbed;
};

dvm::render::RenderOptions OptionsFor(const Case& c) {
  dvm::render::RenderOptions o;
  o.scene.width_px = 360;
  o.scene.height_px = 288;
  o.scene.mouth_width_px = c.mouth_width_px;
  if (c.perturbed) {
    o.scene.noise_sigma = 2.0;
    o.scene.blur_sigma_px = 0.7;
    o.scene.light_drift = 0.1;
    o.scene.motion = true;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  long frames = 1000;
  std::string dir = "/tmp";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--frames") == 0) frames = std::atol(argv[i + 1]);
    if (std::strcmp(argv[i], "--dir") == 0) dir = argv[i + 1];
  }
  av_log_set_level(AV_LOG_ERROR);
  cpu_set_t one_core;
  CPU_ZERO(&one_core);
  CPU_SET(sched_getcpu(), &one_core);
  const bool pinned = sched_setaffinity(0, sizeof(one_core), &one_core) == 0;
  const dvm::media::FrameRate rate{25, 1};
  const auto syllables = dvm::model::ParsePinyinList("ba1 ma3 zhuang1 a1 yu2 shi4 po1 de5 lv4 xie2");
  dvm::model::Timeline timeline;
  dvm::model::SyllableTiming timing;
  std::vector<dvm::model::PinyinSyllable> spoken;
  while (dvm::model::TimelineEndMs(dvm::model::LayOutSyllables(spoken, timing)) < rate.FrameTimeMs(frames)) {
    spoken.push_back(syllables[spoken.size() % syllables.size()]);
  }
  timeline = dvm::model::LayOutSyllables(spoken, timing);
  std::vector<double> times = dvm::render::FrameTimesMs(rate.FrameTimeMs(frames - 1), rate);
  const auto curves = dvm::render::FrameCurvesFromModel(dvm::model::DefaultModel(), timeline, times);
  const std::string video = dir + "/bench_render_" + std::to_string(getpid()) + ".mp4";
  const std::string truth = dir + "/bench_render_" + std::to_string(getpid()) + ".csv";

  std::printf("render bench: %ld frames at 360x288, 25 fps, CRF 23, preset veryfast, 1 encoder thread, %s\n",
              frames, pinned ? "pinned to one core" : "NOT pinned (sched_setaffinity failed)");
  std::printf("frames/s per CPU second of the one core (wall-clock frames/s in brackets)\n");
  std::printf("%-24s %20s %12s %14s %8s\n", "case", "end-to-end", "draw only", "encode only", "e2e/enc");
  bool met = true;
  for (const Case& c : {Case{"mouth 40 px, clean", 40.0, false}, Case{"mouth 40 px, perturbed", 40.0, true},
                        Case{"mouth 120 px, clean", 120.0, false}, Case{"mouth 120 px, perturbed", 120.0, true}}) {
    const dvm::render::RenderOptions options = OptionsFor(c);

    Stopwatch watch;
    dvm::render::RenderVideo(curves, nullptr, options, video, truth);
    const double end_to_end = frames / watch.CpuElapsed();
    const double end_to_end_wall = frames / watch.WallElapsed();

    dvm::render::FaceScene scene(options.scene);
    std::vector<dvm::media::VideoFrame> drawn(50);
    watch = Stopwatch{};
    for (long i = 0; i < frames; ++i) {
      const dvm::render::MouthParametersMw m{curves.values[0][i], curves.values[1][i], curves.values[2][i],
                                             curves.values[3][i]};
      scene.Render(times[i], m, &drawn[i % drawn.size()]);
    }
    const double draw = frames / watch.CpuElapsed();

    {
      std::ofstream out(video, std::ios::binary | std::ios::trunc);
      watch = Stopwatch{};
      dvm::media::VideoWriter writer(out, options.WriterOptions(), nullptr, video);
      for (long i = 0; i < frames; ++i) writer.Write(drawn[i % drawn.size()]);
      writer.Finish();
    }
    const double encode = frames / watch.CpuElapsed();
    std::printf("%-24s %8.0f f/s (%5.0f) %8.0f f/s %10.0f f/s %8.2f\n", c.name, end_to_end, end_to_end_wall,
                draw, encode, end_to_end / encode);
    met = met && end_to_end >= 200.0;
  }
  std::remove(video.c_str());
  std::remove(truth.c_str());
  std::printf("target >= 200 frames/s end to end at 360x288: %s\n", met ? "met" : "NOT met");
  return 0;
}
