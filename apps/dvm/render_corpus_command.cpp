// dvm render-corpus: a training corpus with known answers, spoken by espeak-ng and drawn
// from a reference model.

#include <iostream>

#include "command_main.h"
#include "io/model_json.h"
#include "render/corpus_renderer.h"
#include "render_options.h"

int main(int argc, char** argv) {
  std::string list_path, model_path, out_dir;
  dvm::app::RenderCliOptions options;
  dvm::speech::SpeechOptions speech;
  return dvm::app::RunCommand(
      argc, argv, "render-corpus",
      "Render a corpus from a syllable list: per line one recording, spoken by espeak-ng\n"
      "(voice cmn-latn-pinyin) and drawn from the reference model along espeak's phone times.\n"
      "Writes DIR/manifest.tsv and per recording NAME.mp4, NAME.TextGrid, NAME.truth.csv.",
      [&](CLI::App& app) {
        app.add_option("--syllables", list_path, "syllable list: one recording per line")->required();
        app.add_option("--model", model_path, "reference model JSON")->required();
        app.add_option("-o,--output", out_dir, "output folder")->required();
        app.add_option("--rate-wpm", speech.rate_wpm, "espeak speaking rate, words/min")->capture_default_str();
        app.add_option("--lead-ms", speech.lead_ms, "silence before the first syllable")->capture_default_str();
        app.add_option("--pause-ms", speech.pause_ms, "silence between syllables")->capture_default_str();
        app.add_option("--tail-ms", speech.tail_ms, "silence after the last syllable")->capture_default_str();
        dvm::app::AddRenderOptions(app, options);
      },
      [&] {
        dvm::app::QuietFfmpegLog();
        dvm::render::CorpusOptions corpus;
        corpus.render = dvm::app::ToRenderOptions(options);
        corpus.speech = speech;
        std::string why;
        if (!corpus.speech.IsValid(&why)) throw dvm::app::UsageError(why);
        const auto recordings = dvm::render::ReadSyllableList(list_path);
        const auto model = dvm::io::ReadModel(model_path);
        const auto report = dvm::render::RenderCorpus(
            recordings, model, corpus, out_dir,
            [&](size_t k, size_t n, long done, long total) {
              dvm::app::ShowProgress("recording " + std::to_string(k + 1) + "/" + std::to_string(n) +
                                         " " + recordings[k].name, done, total);
            });
        std::cout << "wrote " << report.recordings.size() << " recordings (" << report.frames
                  << " frames) and " << out_dir << "/manifest.tsv\n";
        if (report.clamped_frames > 0) {
          std::cerr << "dvm render-corpus: warning: " << report.clamped_frames
                    << " frames asked for lips thinner than the renderer draws\n";
        }
      });
}
