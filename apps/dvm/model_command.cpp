// dvm model: write the built-in model, or check a model file and summarise it.

#include <iostream>

#include "command_main.h"
#include "io/model_json.h"

int main(int argc, char** argv) {
  std::string check_path, output_path;
  bool write_default = false;
  return dvm::app::RunCommand(
      argc, argv, "model",
      "Write the built-in hand-set model (--default -o M.json), or validate a model file\n"
      "and summarise it (--check M.json).",
      [&](CLI::App& app) {
        auto* def = app.add_flag("--default", write_default, "write the built-in model");
        auto* check = app.add_option("--check", check_path, "model JSON to validate");
        def->excludes(check);
        app.add_option("-o,--output", output_path, "where --default writes (- for stdout)");
      },
      [&] {
        if (write_default) {
          if (output_path.empty()) throw dvm::app::UsageError("--default needs -o FILE");
          const auto model = dvm::model::DefaultModel();
          if (output_path == "-") {
            std::cout << dvm::io::FormatModel(model);
          } else {
            dvm::io::WriteModel(output_path, model);
          }
          return;
        }
        if (check_path.empty()) throw dvm::app::UsageError("give --default or --check FILE");
        const auto model = dvm::io::ReadModel(check_path);
        size_t untrained = 0;
        for (const auto& [name, entry] : model.visemes) untrained += entry.trained ? 0 : 1;
        std::cout << check_path << ": valid dvm model, " << model.parameters.size()
                  << " parameters, " << model.visemes.size() << " visemes (" << untrained
                  << " untrained), " << model.closure.size() << " closure rules, c = "
                  << model.exponent_c;
        if (model.training) {
          std::cout << ", trained with " << model.training->solver << " to RMSE "
                    << model.training->rmse_mw << " MW0";
        }
        std::cout << "\n";
      });
}
