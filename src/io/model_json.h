#pragma once
// Model JSON (SPEC §3): read, validate, write.
//
//   dvm::model::VisemeModel m = dvm::io::ReadModel("model.json");
//   dvm::io::WriteModel("model.json", m);   // atomic
//
// Unknown keys are rejected with their path (e.g. "visemes.a.width.alfa: unknown key"),
// except inside `training`, whose unknown keys are kept and written back. Invalid values
// (non-positive α or θ, a missing parameter, a closure rule naming an unknown viseme) are
// rejected with the key that is wrong. Errors are std::invalid_argument prefixed with the
// file name.

#include <string>

#include "model/viseme_model.h"

namespace dvm::io {

model::VisemeModel ReadModel(const std::string& path);
model::VisemeModel ParseModel(const std::string& text, const std::string& source_name);
std::string FormatModel(const model::VisemeModel& model);
void WriteModel(const std::string& path, const model::VisemeModel& model);

}  // namespace dvm::io
