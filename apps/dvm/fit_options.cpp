#include "fit_options.h"

#include <cstdio>
#include <iostream>

#include "command_main.h"
#include "io/model_json.h"
#include "model/viseme_model.h"

namespace dvm::app {

const char* const kBadLinesHelp =
    "A manifest line that cannot be used (missing or unreadable file, corrupt video, no face\n"
    "found, illegal pinyin, audio that does not hold the transcript, …) is reported on\n"
    "stderr as MANIFEST:LINE: MEDIA: reason and left out; the others are used. What a\n"
    "used video's track asks a person to check (frames where the mouth was lost, a start\n"
    "from a fit shaped as no mouth, interlacing) is printed as MANIFEST:LINE: note.\n"
    "Exit status: 0 when a model was written (even if some lines were bad: see stderr),\n"
    "1 when no line is trainable, when any line is bad under --strict, or on another\n"
    "failure (then no model is written); 2 on a usage error.";

void AddTrainOptions(CLI::App& app, TrainCliOptions& options) {
  app.add_option("manifest", options.manifest_path,
                 "corpus manifest TSV: MEDIA<TAB>pinyin… per line (MEDIA a video, or "
                 "TRACK.csv|LABELS)")
      ->required();
  app.add_option("--solver", options.solver, "ceres, or gd (the paper's gradient descent)")
      ->check(CLI::IsMember({"ceres", "gd"}))
      ->capture_default_str();
  app.add_option("--robust", options.robust, "robust loss against tracking glitches: none, huber, cauchy")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))
      ->capture_default_str();
  app.add_flag("--joint,!--no-joint", options.joint,
               "refine all parameters together after the staged fit (default: on)");
  app.add_option("--start", options.start_path, "start model JSON (default: the built-in model)");
  app.add_flag("--strict", options.strict, "fail (exit 1, no model) if any manifest line is bad");
  app.add_option("-j,--jobs", options.jobs, "recordings measured at once; fitter threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  AddMeasureOptions(app, options.measure);
}

void AddMeasureOptions(CLI::App& app, MeasureCliOptions& options) {
  app.add_option("--roi", options.roi,
                 "track the mouth in this region (x,y,w,h px) of every video instead of below "
                 "a detected face");
  AddDeinterlaceOption(app, options.deinterlace);
  AddStartsOption(app, options.starts);
}

namespace {

// Sets measure.use_roi and measure.roi from the text (empty: leaves them); UsageError.
void ApplyRoi(const std::string& roi_text, pipeline::MeasureOptions* measure) {
  if (roi_text.empty()) return;
  tracking::MouthRegionPx roi;
  char tail = 0;
  if (std::sscanf(roi_text.c_str(), "%d,%d,%d,%d%c", &roi.x, &roi.y, &roi.width, &roi.height, &tail) != 4 ||
      roi.width <= 0 || roi.height <= 0) {
    throw UsageError("--roi wants x,y,w,h in pixels, got '" + roi_text + "'");
  }
  measure->use_roi = true;
  measure->roi = roi;
}

}  // namespace

void ApplyMeasureOptions(const MeasureCliOptions& options, pipeline::MeasureOptions* measure) {
  ApplyRoi(options.roi, measure);
  measure->deinterlace = DeinterlaceMode(options.deinterlace);
  measure->starts = options.starts;
}

pipeline::BuildResult BuildAndReport(const std::string& command, const pipeline::Manifest& manifest,
                                     const pipeline::BuildOptions& options) {
  pipeline::BuildOptions with_progress = options;
  const bool terminal = StderrIsTerminal();
  if (terminal) {
    with_progress.progress = [](size_t done, size_t total, const pipeline::EntryOutcome& o) {
      std::cerr << "\r\033[K[" << done << "/" << total << "] " << o.media
                << (o.status == pipeline::EntryStatus::kFailed ? " (failed)" : "") << std::flush;
    };
  }
  pipeline::BuildResult built = pipeline::BuildCorpus(manifest, with_progress);
  if (terminal) std::cerr << "\r\033[K";
  for (const pipeline::LineProblem& p : built.bad_lines) {
    std::cerr << "dvm-" << command << ": " << pipeline::DescribeProblem(manifest.path, p) << "\n";
  }
  // What the used recordings' tracks ask a person to check (cached ones too: they are
  // as true as when measured).
  for (const pipeline::EntryOutcome& o : built.outcomes) {
    if (o.status != pipeline::EntryStatus::kUsed) continue;
    for (const std::string& note : o.notes) {
      std::cerr << "dvm-" << command << ": " << manifest.path << ":" << o.line << ": " << note << "\n";
    }
  }
  return built;
}

void FitAndWrite(const std::string& command, const TrainCliOptions& options,
                 const pipeline::Manifest& manifest, const pipeline::BuildResult& built,
                 bool reproducible) {
  const size_t lines = manifest.entries.size() + manifest.problems.size();
  if (built.corpus.recordings.empty()) {
    throw std::runtime_error(manifest.path + ": no trainable recording (" +
                             std::to_string(built.bad_lines.size()) + " of " +
                             std::to_string(lines) + " lines bad); no model written");
  }
  if (options.strict && !built.bad_lines.empty()) {
    throw std::runtime_error(manifest.path + ": " + std::to_string(built.bad_lines.size()) +
                             " bad lines (--strict); no model written");
  }
  const model::VisemeModel start =
      options.start_path.empty() ? model::DefaultModel() : io::ReadModel(options.start_path);
  fit::FitOptions fit;
  fit.solver = options.solver == "gd" ? fit::Solver::kGradientDescent : fit::Solver::kCeres;
  fit.problem.robust = options.robust == "huber"    ? fit::RobustLoss::kHuber
                       : options.robust == "cauchy" ? fit::RobustLoss::kCauchy
                                                    : fit::RobustLoss::kNone;
  fit.joint = options.joint;
  fit.threads = options.jobs;
  if (StderrIsTerminal()) {
    fit.progress = [](const std::string& stage) { std::cerr << "\r\033[Kfitting: " << stage << std::flush; };
  }
  fit::FitResult result = fit::FitModel(built.corpus, start, fit);
  if (StderrIsTerminal()) std::cerr << "\r\033[K";
  model::VisemeModel trained = result.model;
  if (trained.training) {
    trained.training->corpus_json = pipeline::CorpusJson(manifest, built);
    if (reproducible) {
      for (model::StageReport& s : trained.training->stages) s.seconds = 0.0;
    }
  }
  io::WriteModel(options.output_path, trained);

  std::cout << "trained on " << built.used << " of " << lines << " manifest lines ("
            << built.bad_lines.size() << " bad, " << built.measured << " measured now, "
            << built.cached << " from cache)\n";
  for (const fit::StageSummary& s : result.stages) {
    std::printf("  %-16s rmse %.5f MW0  %7.2f s  %d solves\n", s.name.c_str(), s.rmse_mw,
                s.seconds, s.problems);
  }
  std::printf("final rmse %.5f MW0 over %zu recordings, c = %.4f, %zu visemes trained, %zu "
              "untrained, %.2f s\n",
              result.rmse_mw, built.corpus.recordings.size(), result.model.exponent_c,
              result.trained.size(), result.untrained.size(), result.seconds);
  std::cout << "wrote " << options.output_path << std::endl;
  (void)command;
}

}  // namespace dvm::app
