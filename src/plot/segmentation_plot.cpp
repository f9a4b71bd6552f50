#include "plot/segmentation_plot.h"

#include <algorithm>

namespace dvm::plot {
namespace {

// Phone and syllable labels as marks: a tick at every boundary, the label between.
std::vector<Mark> TimelineMarks(const model::Timeline& timeline) {
  std::vector<Mark> marks;
  for (const auto& p : timeline.phones) {
    marks.push_back({p.start_ms, model::IsSilence(p.viseme) ? "" : p.viseme});
  }
  if (!timeline.phones.empty()) marks.push_back({timeline.phones.back().end_ms, ""});
  return marks;
}

std::vector<Mark> SyllableMarks(const model::Timeline& timeline) {
  std::vector<Mark> marks;
  for (const auto& s : timeline.syllables) {
    marks.push_back({s.start_ms, s.pinyin});
    marks.push_back({s.end_ms, ""});
  }
  return marks;
}

std::vector<double> Constant(size_t n, double value) { return std::vector<double>(n, value); }

}  // namespace

Figure PlotSegmentation(const audio::RecordingSegmentation& recording,
                        const SegmentationPlotOptions& options) {
  const audio::AudioClip& clip = recording.clip;
  const audio::Segmentation& seg = recording.segmentation;
  Figure figure(options.width_px, options.height_px,
                options.title.empty() ? clip.source_name : options.title);
  figure.SetTimeRange(clip.start_ms, clip.start_ms + clip.DurationMs());

  const size_t columns = static_cast<size_t>(std::max(1, options.width_px - 90));
  const audio::WaveformEnvelope envelope = audio::MakeWaveformEnvelope(clip, columns);
  std::vector<double> x, lo, hi;
  for (size_t i = 0; i < envelope.min.size(); ++i) {
    x.push_back(envelope.start_ms + (static_cast<double>(i) + 0.5) * envelope.column_ms);
    lo.push_back(envelope.min[i]);
    hi.push_back(envelope.max[i]);
  }
  Panel& wave = figure.AddPanel("waveform, syllables", 0.8);
  wave.AddLine(x, hi, {70, 110, 160});
  wave.AddLine(x, lo, {70, 110, 160});
  wave.SetMarks(SyllableMarks(recording.timeline));

  const audio::FeatureTrack& track = seg.features.track;
  std::vector<double> t;
  for (size_t k = 0; k < track.size(); ++k) t.push_back(track.FrameTimeMs(k));
  Panel& energy = figure.AddPanel("log energy (dB): noise floor, lower and upper threshold dashed", 1.0);
  energy.AddLine(t, track.log_energy_db, {20, 20, 20});
  energy.AddLine(t, Constant(t.size(), seg.noise_floor_db), {150, 150, 150}, Stroke::kDashed);
  energy.AddLine(t, Constant(t.size(), seg.lower_threshold_db), {44, 160, 44}, Stroke::kDashed);
  energy.AddLine(t, Constant(t.size(), seg.upper_threshold_db), {214, 39, 40}, Stroke::kDashed);
  energy.SetMarks(TimelineMarks(recording.timeline));

  Panel& zcr = figure.AddPanel("zero crossings per second", 0.8);
  zcr.AddLine(t, track.zcr_per_s, {148, 103, 189});
  zcr.SetMarks(TimelineMarks(recording.timeline));
  return figure;
}

}  // namespace dvm::plot
