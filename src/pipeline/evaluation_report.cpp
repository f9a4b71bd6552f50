#include "pipeline/evaluation_report.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "fit/compiled_corpus.h"
#include "io/json_text.h"

namespace dvm::pipeline {
namespace {

std::string ScoreJson(const fit::ParameterScore& s) {
  return "{\"frames\": " + std::to_string(s.frames) + ", \"rmse_mw\": " + io::JsonNumber(s.rmse_mw) +
         ", \"correlation\": " + io::JsonNumber(s.correlation) + "}";
}

std::string Cell(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

}  // namespace

fit::EvaluationReport EvaluateCorpus(const model::VisemeModel& model, const BuildResult& built) {
  if (built.corpus.recordings.empty()) {
    throw std::invalid_argument("no recording of the manifest could be evaluated");
  }
  if (built.corpus.parameters != model.parameters) {
    throw std::invalid_argument("the model's parameters differ from the corpus's");
  }
  const fit::CompiledCorpus compiled(built.corpus, model);
  return fit::EvaluateModel(model, compiled);
}

std::string FormatEvaluationTable(const fit::EvaluationReport& report, const BuildResult& built) {
  std::string out;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%-28s %5s %7s", "recording", "line", "frames");
  out += buffer;
  for (const std::string& p : report.parameters) {
    std::snprintf(buffer, sizeof(buffer), " %9s %6s", (p.substr(0, 9)).c_str(), "r");
    out += buffer;
  }
  out += "  rmse_mw\n";
  auto row = [&](const std::string& name, const std::string& line, long frames,
                 const std::vector<fit::ParameterScore>& scores, double all) {
    std::snprintf(buffer, sizeof(buffer), "%-28s %5s %7ld", name.substr(0, 28).c_str(), line.c_str(), frames);
    out += buffer;
    for (const fit::ParameterScore& s : scores) {
      std::snprintf(buffer, sizeof(buffer), " %9s %6s", Cell(s.rmse_mw, 5).c_str(),
                    Cell(s.correlation, 3).c_str());
      out += buffer;
    }
    out += "  " + Cell(all, 5) + "\n";
  };
  for (size_t i = 0; i < report.recordings.size(); ++i) {
    const fit::RecordingScore& r = report.recordings[i];
    const EntryOutcome& o = built.outcomes[built.corpus_outcomes[i]];
    long frames = r.parameters.empty() ? 0 : r.parameters[0].frames;
    row(r.name, std::to_string(o.line), frames, r.parameters, r.all.rmse_mw);
  }
  long frames = report.totals.empty() ? 0 : report.totals[0].frames;
  row("all", "", frames, report.totals, report.all.rmse_mw);
  return out;
}

std::string FormatEvaluationJson(const fit::EvaluationReport& report, const BuildResult& built,
                                 const std::string& model_path, const std::string& manifest_path) {
  std::string out = "{\n  \"format\": \"dvm-eval\", \"version\": 1,\n  \"model\": " +
                    io::JsonString(model_path) + ", \"manifest\": " + io::JsonString(manifest_path) +
                    ",\n  \"parameters\": [";
  for (size_t p = 0; p < report.parameters.size(); ++p) {
    out += (p ? ", " : "") + io::JsonString(report.parameters[p]);
  }
  out += "],\n  \"recordings\": [";
  for (size_t i = 0; i < report.recordings.size(); ++i) {
    const fit::RecordingScore& r = report.recordings[i];
    const EntryOutcome& o = built.outcomes[built.corpus_outcomes[i]];
    out += std::string(i ? "," : "") + "\n    {\"name\": " + io::JsonString(r.name) +
           ", \"line\": " + std::to_string(o.line) + ", \"media\": " + io::JsonString(o.media) +
           ", \"frames\": " + std::to_string(r.parameters.empty() ? 0L : r.parameters[0].frames) +
           ", \"rmse_mw\": " + io::JsonNumber(r.all.rmse_mw) + ",\n     \"notes\": [";
    for (size_t k = 0; k < o.notes.size(); ++k) out += (k ? ", " : "") + io::JsonString(o.notes[k]);
    out += "],\n     \"parameters\": {";
    for (size_t p = 0; p < r.parameters.size(); ++p) {
      out += (p ? ", " : "") + io::JsonString(report.parameters[p]) + ": " + ScoreJson(r.parameters[p]);
    }
    out += "}}";
  }
  out += "\n  ],\n  \"totals\": {";
  for (size_t p = 0; p < report.totals.size(); ++p) {
    out += (p ? ", " : "") + io::JsonString(report.parameters[p]) + ": " + ScoreJson(report.totals[p]);
  }
  out += "},\n  \"frames\": " + std::to_string(report.totals.empty() ? 0L : report.totals[0].frames) +
         ", \"rmse_mw\": " + io::JsonNumber(report.all.rmse_mw) + ",\n  \"bad_lines\": [";
  for (size_t i = 0; i < built.bad_lines.size(); ++i) {
    const LineProblem& b = built.bad_lines[i];
    out += std::string(i ? "," : "") + "\n    {\"line\": " + std::to_string(b.line) +
           ", \"media\": " + io::JsonString(b.media) + ", \"reason\": " + io::JsonString(b.reason) + "}";
  }
  out += std::string(built.bad_lines.empty() ? "" : "\n  ") + "]\n}\n";
  return out;
}

}  // namespace dvm::pipeline
