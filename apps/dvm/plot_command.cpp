// dvm plot: the paper's figure for an utterance — dominance shares over time, the blended
// curve, the phone labels, and a measured track dotted over the curve; or, with --audio,
// the segmenter's evidence: waveform, energy, zero crossings and the cuts.

#include <cstdio>

#include "command_main.h"
#include "io/curve_csv.h"
#include "plot/measured.h"
#include "plot/segmentation_plot.h"
#include "plot/utterance_plot.h"
#include "utterance_options.h"

int main(int argc, char** argv) {
  dvm::app::UtteranceOptions utterance;
  std::vector<std::string> parameters = {"opening"};
  std::string track_path, curves_path, output_path, size = "1200x0";
  std::string audio_path, transcript;
  double mw0_px = 0.0;
  return dvm::app::RunCommand(
      argc, argv, "plot",
      "Draw dominance shares and the model's curve for an utterance as a PNG, with a\n"
      "measured track (px, normalised by MW0) or curve CSV (MW0) dotted over it.\n"
      "With --audio REC: the recording's waveform, log energy, zero-crossing rate and the\n"
      "segmenter's syllable and initial/final cuts.",
      [&](CLI::App& app) {
        dvm::app::AddUtteranceOptions(app, utterance);
        app.add_option("-p,--parameter", parameters, "parameters to draw (or 'all')")
            ->capture_default_str();
        auto* track = app.add_option("--track", track_path, "measured track CSV (px)");
        app.add_option("--curves", curves_path, "measured or true curves CSV (MW0)")->excludes(track);
        app.add_option("--mw0-px", mw0_px, "neutral mouth width of the track (default: from its silent frames)");
        app.add_option("--size", size, "WIDTHxHEIGHT in px (height 0: 360 per parameter)")
            ->capture_default_str();
        app.add_option("--audio", audio_path, "plot the segmentation of this recording instead");
        app.add_option("--transcript", transcript, "with --audio: the pinyin spoken");
        app.add_option("-o,--output", output_path, "PNG to write")->required();
      },
      [&] {
        if (!audio_path.empty()) {
          dvm::audio::SegmentOptions segment;
          segment.transcript = transcript;
          dvm::plot::SegmentationPlotOptions options;
          if (std::sscanf(size.c_str(), "%dx%d", &options.width_px, &options.height_px) != 2) {
            throw dvm::app::UsageError("--size must look like 1400x800");
          }
          if (options.height_px <= 0) options.height_px = 800;
          dvm::plot::PlotSegmentation(dvm::audio::SegmentRecording(audio_path, segment), options)
              .WritePng(output_path);
          return;
        }
        const auto model = dvm::app::LoadModel(utterance);
        const auto timeline = dvm::app::LoadTimeline(utterance);
        dvm::plot::UtterancePlotOptions options;
        options.parameters = parameters;
        if (parameters.size() == 1 && parameters[0] == "all") options.parameters = model.parameters;
        if (std::sscanf(size.c_str(), "%dx%d", &options.width_px, &options.height_px) != 2) {
          throw dvm::app::UsageError("--size must look like 1200x720");
        }
        options.title = utterance.labels_path.empty() ? utterance.pinyin : utterance.labels_path;
        std::vector<dvm::plot::MeasuredCurve> measured;
        if (!track_path.empty()) {
          measured = dvm::plot::MeasuredFromTrack(dvm::io::ReadTrack(track_path), timeline,
                                                  mw0_px, "tracked");
        } else if (!curves_path.empty()) {
          measured = dvm::plot::MeasuredFromCurves(dvm::io::ReadCurves(curves_path), "measured");
        }
        dvm::plot::PlotUtterance(model, timeline, options, measured).WritePng(output_path);
      });
}
