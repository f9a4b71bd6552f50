// dvm batch MANIFEST -o model.json --cache DIR [--jobs N] [--shard K/N] [--retry-failed]

#include <iostream>

#include "command_main.h"
#include "fit_options.h"
#include "media/video_reader.h"

int main(int argc, char** argv) {
  dvm::app::TrainCliOptions options;
  std::string cache_dir, shard_text;
  bool retry_failed = false;
  return dvm::app::RunCommand(
      argc, argv, "batch",
      std::string(
          "Retrain in batch: like `dvm train`, with every recording's measurements (track and\n"
          "segmentation) cached in DIR under the SHA-256 of its video, transcript and the\n"
          "measuring version. A rerun measures only new or changed recordings; a run killed\n"
          "at any moment loses only the recordings in progress (every cache file and the\n"
          "model are written atomically). The model file is byte-identical for the same\n"
          "corpus whatever --jobs: wall times are printed, not written into it\n"
          "(training.stages[].seconds are 0).\n"
          "--shard K/N measures only every N-th video line (the K-th of each N) into the\n"
          "cache and writes no model: run shards 1/N … N/N on separate machines sharing\n"
          "DIR, then once without --shard to fit from the cache. A shard exits 1 only when\n"
          "every recording it had to measure failed.\n"
          "Failures of content (no face, audio without the transcript's syllables) are cached\n"
          "and reported again without measuring; I/O failures are retried on every run;\n"
          "a changed file has a new hash and is measured again, --retry-failed retries all.\n") +
          dvm::app::kBadLinesHelp,
      [&](CLI::App& app) {
        dvm::app::AddTrainOptions(app, options);
        app.add_option("-o,--output", options.output_path, "model JSON to write (not with --shard)");
        app.add_option("--cache", cache_dir, "cache folder (created if missing; may be shared)")->required();
        app.add_option("--shard", shard_text, "K/N: measure only this part of the corpus");
        app.add_flag("--retry-failed", retry_failed, "measure again the recordings whose failure is cached");
      },
      [&] {
        dvm::pipeline::BuildOptions build;
        build.jobs = options.jobs;
        dvm::app::ApplyMeasureOptions(options.measure, &build.measure);
        build.cache_dir = cache_dir;
        build.retry_failed = retry_failed;
        if (!shard_text.empty()) {
          try {
            dvm::pipeline::ParseShard(shard_text, &build.shard_index, &build.shard_count);
          } catch (const std::invalid_argument& e) {
            throw dvm::app::UsageError(e.what());
          }
          if (!options.output_path.empty()) {
            throw dvm::app::UsageError("--shard measures into the cache only: leave out -o, and "
                                       "fit with a final run without --shard");
          }
        } else if (options.output_path.empty()) {
          throw dvm::app::UsageError("-o,--output is required (unless --shard)");
        }
        dvm::media::SilenceLibavLog();
        const auto manifest = dvm::pipeline::ReadManifest(options.manifest_path);
        const auto built = dvm::app::BuildAndReport("batch", manifest, build);
        if (!shard_text.empty()) {
          std::cout << "shard " << shard_text << ": " << built.used << " recordings ready ("
                    << built.measured << " measured now, " << built.cached << " cached), "
                    << built.failed << " failed, " << built.skipped << " left to other shards\n";
          if (built.used == 0 && built.failed > 0) {
            throw std::runtime_error(manifest.path + ": no recording of shard " + shard_text +
                                     " could be measured");
          }
          return;
        }
        dvm::app::FitAndWrite("batch", options, manifest, built, true);
      });
}
