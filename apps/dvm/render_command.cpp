// dvm render: a synthetic talking mouth from a model and labels, or from curves, as an
// H.264 MP4 (with a soundtrack when given) and its truth CSV.

#include <algorithm>
#include <iostream>

#include "command_main.h"
#include "io/curve_csv.h"
#include "render/sound_file.h"
#include "render/video_renderer.h"
#include "render_options.h"
#include "utterance_options.h"

int main(int argc, char** argv) {
  dvm::app::UtteranceOptions utterance;
  dvm::app::RenderCliOptions options;
  std::string curves_path, audio_path, video_path, truth_path;
  return dvm::app::RunCommand(
      argc, argv, "render",
      "Render a synthetic talking mouth whose truth is known.\n"
      "The mouth follows a model along phone labels (or pinyin), or a curve CSV (MW0 units);\n"
      "the video runs from 0 ms to the end of the labels, curves or audio, whichever is last.",
      [&](CLI::App& app) {
        auto* model = app.add_option("--model", utterance.model_path,
                                     "model JSON (default: the built-in hand-set model)");
        auto* labels = app.add_option("--labels", utterance.labels_path,
                                      "phone labels: Praat .TextGrid or Audacity .txt/.tsv");
        auto* pinyin = app.add_option("--pinyin", utterance.pinyin, "pinyin, e.g. \"ba1 ma3\"");
        app.add_option("--syllable-ms", utterance.timing.syllable_ms, "with --pinyin: syllable duration")
            ->capture_default_str();
        app.add_option("--pause-ms", utterance.timing.pause_ms, "with --pinyin: pause between syllables")
            ->capture_default_str();
        auto* curves = app.add_option("--curves", curves_path, "curve CSV (time_ms,width,opening,upper,lower)");
        curves->excludes(model)->excludes(labels)->excludes(pinyin);
        labels->excludes(pinyin);
        app.add_option("-o,--output", video_path, "MP4 to write")->required();
        app.add_option("--truth", truth_path, "truth CSV to write")->required();
        app.add_option("--audio", audio_path, "soundtrack to mux (WAV, FLAC, Ogg …)");
        dvm::app::AddRenderOptions(app, options);
      },
      [&] {
        dvm::app::QuietFfmpegLog();
        const dvm::render::RenderOptions render = dvm::app::ToRenderOptions(options);
        if (curves_path.empty() && utterance.labels_path.empty() && utterance.pinyin.empty()) {
          throw dvm::app::UsageError("give --model and --labels (or --pinyin), or --curves");
        }
        dvm::media::AudioTrack audio;
        if (!audio_path.empty()) audio = dvm::render::ReadSoundFile(audio_path);
        const dvm::media::FrameRate rate = dvm::media::FrameRateFromFps(render.fps);

        dvm::model::Curves frame_curves;
        if (!curves_path.empty()) {
          const dvm::model::Curves input = dvm::io::ReadCurves(curves_path);
          if (input.times_ms.empty()) throw std::invalid_argument("'" + curves_path + "' has no samples");
          const double end_ms = std::max(input.times_ms.back(), audio.duration_ms());
          frame_curves = dvm::render::FrameCurvesFromCurves(input, dvm::render::FrameTimesMs(end_ms, rate));
        } else {
          const auto model = dvm::app::LoadModel(utterance);
          const auto timeline = dvm::app::LoadTimeline(utterance);
          const double end_ms = std::max(dvm::model::TimelineEndMs(timeline), audio.duration_ms());
          frame_curves = dvm::render::FrameCurvesFromModel(model, timeline,
                                                           dvm::render::FrameTimesMs(end_ms, rate));
        }
        const auto report = dvm::render::RenderVideo(
            frame_curves, audio_path.empty() ? nullptr : &audio, render, video_path, truth_path,
            [&](long done, long total) { dvm::app::ShowProgress(video_path, done, total); });
        if (report.clamped_frames > 0) {
          std::cerr << "dvm render: warning: " << report.clamped_frames
                    << " frames asked for lips thinner than the renderer draws; their truth is "
                       "what was drawn\n";
        }
      });
}
