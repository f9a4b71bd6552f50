#include "utterance_options.h"

#include "command_main.h"
#include "io/labels.h"
#include "io/model_json.h"

namespace dvm::app {

void AddUtteranceOptions(CLI::App& app, UtteranceOptions& o) {
  app.add_option("--model", o.model_path, "model JSON (default: the built-in hand-set model)");
  auto* labels = app.add_option("--labels", o.labels_path,
                                "phone labels: Praat .TextGrid or Audacity .txt/.tsv");
  auto* pinyin = app.add_option("--pinyin", o.pinyin, "pinyin with tone digits, e.g. \"ni3 hao3\"");
  labels->excludes(pinyin);
  app.add_option("--syllable-ms", o.timing.syllable_ms, "with --pinyin: syllable duration")
      ->capture_default_str();
  app.add_option("--pause-ms", o.timing.pause_ms, "with --pinyin: pause between syllables")
      ->capture_default_str();
  app.add_option("--lead-ms", o.timing.lead_ms, "with --pinyin: silence before and after")
      ->capture_default_str();
  app.add_option("--initial-fraction", o.timing.initial_fraction,
                 "with --pinyin: share of a syllable taken by its initial")
      ->capture_default_str();
  auto* fps = app.add_option("--fps", o.fps, "sample at this frame rate");
  auto* step = app.add_option("--step-ms", o.grid.step_ms, "sample every S ms")->capture_default_str();
  fps->excludes(step);
}

model::VisemeModel LoadModel(const UtteranceOptions& o) {
  return o.model_path.empty() ? model::DefaultModel() : io::ReadModel(o.model_path);
}

model::Timeline LoadTimeline(const UtteranceOptions& o) {
  if (!o.labels_path.empty()) return io::ReadLabels(o.labels_path);
  if (o.pinyin.empty()) throw UsageError("give --labels FILE or --pinyin \"…\"");
  model::SyllableTiming timing = o.timing;
  timing.tail_ms = timing.lead_ms;
  std::string why;
  if (!timing.IsValid(&why)) throw UsageError(why);
  return model::LayOutSyllables(model::ParsePinyinList(o.pinyin), timing);
}

model::TimeGrid Grid(const UtteranceOptions& o) {
  model::TimeGrid grid = o.grid;
  if (o.fps != 0.0) {
    if (!(o.fps > 0.0)) throw UsageError("--fps must be positive");
    grid.step_ms = 1000.0 / o.fps;
  }
  std::string why;
  if (!grid.IsValid(&why)) throw UsageError(why);
  return grid;
}

}  // namespace dvm::app
