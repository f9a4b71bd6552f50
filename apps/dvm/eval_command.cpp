// dvm eval --model model.json MANIFEST [--report r.json] [--cache DIR] [--jobs N]

#include <iostream>

#include "command_main.h"
#include "fit_options.h"
#include "io/atomic_file.h"
#include "io/model_json.h"
#include "media/video_reader.h"
#include "pipeline/evaluation_report.h"

int main(int argc, char** argv) {
  std::string model_path, manifest_path, report_path, cache_dir;
  dvm::app::MeasureCliOptions measure;
  int jobs = 1;
  return dvm::app::RunCommand(
      argc, argv, "eval",
      "Compare a model's curves with the measured ones of a corpus: per recording and per\n"
      "parameter the RMSE (MW0 units) and the correlation over the valid frames, as a table\n"
      "on stdout and, with --report, as JSON. Videos are tracked and segmented as in\n"
      "`dvm train` (with --cache, measurements cached by `dvm batch` are reused); ready\n"
      "TRACK.csv|LABELS pairs are read as they are, so a rendered corpus's truth.csv with\n"
      "its TextGrid measures a model against the truth. Bad lines are reported on stderr\n"
      "and left out, and what a used video's track asks a person to check (lost frames, a\n"
      "start shaped as no mouth, interlacing) is printed too and listed per recording in\n"
      "the report's notes; exit 1 when no line can be evaluated.",
      [&](CLI::App& app) {
        app.add_option("--model", model_path, "model JSON")->required();
        app.add_option("manifest", manifest_path, "corpus manifest TSV")->required();
        app.add_option("--report", report_path, "JSON report to write");
        app.add_option("--cache", cache_dir, "measurement cache folder (as dvm batch)");
        app.add_option("-j,--jobs", jobs, "recordings measured at once")
            ->check(CLI::Range(1, 256))
            ->capture_default_str();
        dvm::app::AddMeasureOptions(app, measure);
      },
      [&] {
        dvm::pipeline::BuildOptions build;
        dvm::app::ApplyMeasureOptions(measure, &build.measure);
        dvm::media::SilenceLibavLog();
        const auto model = dvm::io::ReadModel(model_path);
        const auto manifest = dvm::pipeline::ReadManifest(manifest_path);
        build.jobs = jobs;
        build.cache_dir = cache_dir;
        build.parameters = model.parameters;
        const auto built = dvm::app::BuildAndReport("eval", manifest, build);
        if (built.corpus.recordings.empty()) {
          throw std::runtime_error(manifest_path + ": no recording could be evaluated");
        }
        const auto report = dvm::pipeline::EvaluateCorpus(model, built);
        std::cout << dvm::pipeline::FormatEvaluationTable(report, built);
        if (!report_path.empty()) {
          dvm::io::WriteFileAtomically(
              report_path, dvm::pipeline::FormatEvaluationJson(report, built, model_path, manifest_path));
        }
      });
}
