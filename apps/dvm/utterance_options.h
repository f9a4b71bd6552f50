#pragma once
// Command-line options shared by commands that take an utterance: a model, and labels or
// pinyin, on a time grid.

#include <CLI/CLI.hpp>
#include <string>

#include "model/pinyin.h"
#include "model/utterance_input.h"
#include "model/viseme_model.h"

namespace dvm::app {

struct UtteranceOptions {
  std::string model_path;  // empty: the built-in default model
  std::string labels_path;
  std::string pinyin;
  model::SyllableTiming timing;
  double fps = 0.0;
  model::TimeGrid grid;
};

void AddUtteranceOptions(CLI::App& app, UtteranceOptions& options);

model::VisemeModel LoadModel(const UtteranceOptions& options);
model::Timeline LoadTimeline(const UtteranceOptions& options);  // throws UsageError
model::TimeGrid Grid(const UtteranceOptions& options);

}  // namespace dvm::app
