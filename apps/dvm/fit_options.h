#pragma once
// What `dvm train` and `dvm batch` share: the fit options on the command line, the
// corpus pass with its progress and bad-line report, the fit and the model's write.

#include <CLI/CLI.hpp>
#include <string>

#include "fit/staged_fitter.h"
#include "pipeline/corpus_builder.h"
#include "pipeline/manifest.h"
#include "video_options.h"

namespace dvm::app {

// How the videos of a manifest are measured: --roi, --deinterlace, --starts.
struct MeasureCliOptions {
  std::string roi;
  std::string deinterlace = "frames";
  int starts = 1;
};

struct TrainCliOptions {
  std::string manifest_path;
  std::string output_path;
  std::string solver = "ceres";
  std::string robust = "none";
  std::string start_path;  // empty: the built-in model
  bool joint = true;
  bool strict = false;
  int jobs = 1;
  MeasureCliOptions measure;
};

// --solver, --robust, --joint/--no-joint, --start, --strict, --jobs and the measure options.
void AddTrainOptions(CLI::App& app, TrainCliOptions& options);

// --roi x,y,w,h (where the tracker searches the mouth instead of below a detected face),
// --deinterlace and --starts.
void AddMeasureOptions(CLI::App& app, MeasureCliOptions& options);
// Sets how `measure` reads and tracks the videos; UsageError.
void ApplyMeasureOptions(const MeasureCliOptions& options, pipeline::MeasureOptions* measure);

// The exit-status paragraph of --help for train and batch.
extern const char* const kBadLinesHelp;

// Builds the corpus (printing progress on a terminal), then prints to stderr every bad
// line as "dvm-NAME: manifest:LINE: MEDIA: reason" and every used line's notes (what its
// track asks a person to check, EntryOutcome::notes) as "dvm-NAME: manifest:LINE: note".
pipeline::BuildResult BuildAndReport(const std::string& command, const pipeline::Manifest& manifest,
                                     const pipeline::BuildOptions& options);

// Fits the corpus, fills training.corpus and writes the model atomically; prints a
// summary to stdout. With `reproducible`, wall times are left out of the model file
// (training.stages[].seconds = 0) and printed instead. Throws when nothing is trainable
// or (strict) when any line is bad.
void FitAndWrite(const std::string& command, const TrainCliOptions& options,
                 const pipeline::Manifest& manifest, const pipeline::BuildResult& built,
                 bool reproducible);

}  // namespace dvm::app
