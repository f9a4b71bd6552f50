// dvm synth: the model's curves for a phone timeline, on a regular time grid.

#include <iostream>

#include "command_main.h"
#include "io/curve_csv.h"
#include "io/labels.h"
#include "model/synthesis.h"
#include "utterance_options.h"

int main(int argc, char** argv) {
  dvm::app::UtteranceOptions utterance;
  std::string output_path;
  std::string labels_out_path;
  return dvm::app::RunCommand(
      argc, argv, "synth",
      "Synthesise mouth-parameter curves (MW0 units) for a phone timeline.\n"
      "The curves run from the first label's start to the last label's end.",
      [&](CLI::App& app) {
        dvm::app::AddUtteranceOptions(app, utterance);
        app.add_option("-o,--output", output_path, "curve CSV to write (- for stdout)")->required();
        app.add_option("--labels-out", labels_out_path,
                       "also write the timeline used (.TextGrid or .txt), e.g. for --pinyin");
      },
      [&] {
        const auto model = dvm::app::LoadModel(utterance);
        const auto timeline = dvm::app::LoadTimeline(utterance);
        const auto times = dvm::model::TimesForTimeline(timeline, dvm::app::Grid(utterance));
        const auto curves = dvm::model::Synthesize(model, timeline, times);
        if (output_path == "-") {
          std::cout << dvm::io::FormatCurves(curves);
        } else {
          dvm::io::WriteCurves(output_path, curves);
        }
        if (!labels_out_path.empty()) dvm::io::WriteLabels(labels_out_path, timeline);
      });
}
