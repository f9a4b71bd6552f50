// dvm segment INPUT [--transcript "ba1 ma1 …"] -o out.TextGrid|out.txt [--features f.csv]

#include <iostream>
#include <string>

#include "audio/segment_recording.h"
#include "command_main.h"
#include "io/labels.h"

int main(int argc, char** argv) {
  std::string input, output, features_path;
  dvm::audio::SegmentOptions options;
  return dvm::app::RunCommand(
      argc, argv, "segment",
      "Cut a recording's audio (WAV, FLAC, Ogg, or the audio of any video) into syllables "
      "and their initial/final parts, by short-time energy and zero-crossing rate.",
      [&](CLI::App& app) {
        app.add_option("input", input, "recording (audio file or video with audio)")->required();
        app.add_option("-o,--output", output,
                       "labels to write: .TextGrid (tiers syllables, phones) or .txt/.tsv "
                       "(Audacity)")
            ->required();
        app.add_option("--transcript", options.transcript,
                       "the syllables spoken, pinyin with tone digits (\"ba1 ma1\"): forces "
                       "the count and gives the phones their viseme names");
        app.add_option("--features", features_path,
                       "also write the feature track as CSV (time_ms,log_energy,zcr,syllable)");
        app.add_option("--window-ms", options.segmenter.features.window_ms, "analysis window")
            ->capture_default_str();
        app.add_option("--hop-ms", options.segmenter.features.hop_ms, "analysis hop")
            ->capture_default_str();
        app.add_option("--min-pause-ms", options.segmenter.min_pause_ms,
                       "shorter pauses do not separate syllables")
            ->capture_default_str();
        app.add_option("--min-syllable-ms", options.segmenter.min_syllable_ms,
                       "shorter sounds are not syllables")
            ->capture_default_str();
      },
      [&] {
        std::string why;
        if (!options.segmenter.IsValid(&why)) throw dvm::app::UsageError(why);
        // Audacity reads any label that is not a viseme as a syllable: without a
        // transcript such files get only the pauses as phones (segment_recording.h).
        bool textgrid = false;
        try {
          textgrid = dvm::io::LabelFormatForPath(output) == dvm::io::LabelFormat::kTextGrid;
        } catch (const std::exception& e) {
          throw dvm::app::UsageError(e.what());  // before any work is done
        }
        options.unknown_phones = textgrid ? dvm::audio::UnknownPhones::kInitialFinal
                                          : dvm::audio::UnknownPhones::kOmit;
        const auto result = dvm::audio::SegmentRecording(input, options);
        dvm::io::WriteLabels(output, result.timeline);
        if (!features_path.empty()) dvm::audio::WriteFeatureCsv(features_path, result.segmentation);
        if (dvm::app::StderrIsTerminal()) {
          std::cerr << input << ": " << result.segmentation.syllables.size() << " syllables\n";
        }
      });
}
