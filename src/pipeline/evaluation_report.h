#pragma once
// `dvm eval` as a library call: how well a model's curves follow the measured ones of a
// corpus, per recording and per mouth parameter (RMSE in MW0, Pearson correlation), as a
// table for people and as JSON for programs.
//
//   auto built = dvm::pipeline::BuildCorpus(manifest, options);
//   auto report = dvm::pipeline::EvaluateCorpus(model, built);
//   std::cout << dvm::pipeline::FormatEvaluationTable(report, built);
//   dvm::io::WriteFileAtomically("r.json", dvm::pipeline::FormatEvaluationJson(report, built, …));

#include <string>

#include "fit/model_evaluation.h"
#include "model/viseme_model.h"
#include "pipeline/corpus_builder.h"

namespace dvm::pipeline {

// Throws std::invalid_argument when the corpus is empty or its parameters are not the
// model's.
fit::EvaluationReport EvaluateCorpus(const model::VisemeModel& model, const BuildResult& built);

std::string FormatEvaluationTable(const fit::EvaluationReport& report, const BuildResult& built);

// {"format": "dvm-eval", "version": 1, "model": …, "manifest": …, "parameters": […],
//  "recordings": [{"name", "line", "media", "frames" (video frames scored), "rmse_mw",
//                  "parameters": {"width": {"frames", "rmse_mw", "correlation"}, …}}],
//  "totals": {"width": {…}, …}, "rmse_mw": …, "bad_lines": [{"line", "media", "reason"}]}
// NaN (a constant curve's correlation) is written as null.
std::string FormatEvaluationJson(const fit::EvaluationReport& report, const BuildResult& built,
                                 const std::string& model_path, const std::string& manifest_path);

}  // namespace dvm::pipeline
