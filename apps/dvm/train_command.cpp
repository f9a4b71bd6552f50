// dvm train MANIFEST -o model.json [--solver ceres|gd] [--joint|--no-joint] [--jobs N]

#include "command_main.h"
#include "fit_options.h"
#include "media/video_reader.h"

int main(int argc, char** argv) {
  dvm::app::TrainCliOptions options;
  return dvm::app::RunCommand(
      argc, argv, "train",
      std::string("Learn a model from a corpus manifest: per line, segment the audio with the\n"
                  "transcript and track the video (or read a ready TRACK.csv|LABELS pair),\n"
                  "normalise to MW0, fit the staged DB-DVM learning, write the model with its\n"
                  "`training` metadata and per-viseme RMSE.\n") +
          dvm::app::kBadLinesHelp,
      [&](CLI::App& app) {
        dvm::app::AddTrainOptions(app, options);
        app.add_option("-o,--output", options.output_path, "model JSON to write")->required();
      },
      [&] {
        dvm::media::SilenceLibavLog();
        const auto manifest = dvm::pipeline::ReadManifest(options.manifest_path);
        dvm::pipeline::BuildOptions build;
        build.jobs = options.jobs;
        dvm::app::ApplyMeasureOptions(options.measure, &build.measure);
        const auto built = dvm::app::BuildAndReport("train", manifest, build);
        dvm::app::FitAndWrite("train", options, manifest, built, false);
      });
}
