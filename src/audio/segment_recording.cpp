#include "audio/segment_recording.h"

#include <algorithm>
#include <stdexcept>

#include "io/atomic_file.h"

namespace dvm::audio {

model::Timeline SegmentationTimeline(const std::vector<SyllableCut>& cuts,
                                     const std::vector<model::PinyinSyllable>& transcript,
                                     double start_ms, double end_ms, UnknownPhones unknown) {
  if (!transcript.empty() && transcript.size() != cuts.size()) {
    throw std::invalid_argument("SegmentationTimeline: " + std::to_string(cuts.size()) +
                                " syllables but " + std::to_string(transcript.size()) +
                                " transcript entries");
  }
  model::Timeline timeline;
  double t = std::min(start_ms, cuts.empty() ? start_ms : cuts.front().start_ms);
  auto silence_until = [&](double until_ms) {
    if (until_ms > t) timeline.phones.push_back({t, until_ms, model::kSilence});
  };
  for (size_t i = 0; i < cuts.size(); ++i) {
    const SyllableCut& cut = cuts[i];
    silence_until(cut.start_ms);
    if (!transcript.empty()) {
      timeline.syllables.push_back({cut.start_ms, cut.end_ms, transcript[i].written});
      for (model::Phone& p : model::SyllablePhonesSplit(transcript[i], cut.start_ms,
                                                        cut.final_start_ms, cut.end_ms)) {
        timeline.phones.push_back(std::move(p));
      }
    } else {
      timeline.syllables.push_back({cut.start_ms, cut.end_ms, kUnknownSyllable});
      if (unknown == UnknownPhones::kInitialFinal) {
        if (cut.has_initial()) timeline.phones.push_back({cut.start_ms, cut.final_start_ms, kInitialLabel});
        timeline.phones.push_back({cut.final_start_ms, cut.end_ms, kFinalLabel});
      }
    }
    t = cut.end_ms;
  }
  silence_until(end_ms);
  return timeline;
}

RecordingSegmentation SegmentRecording(const std::string& path, const SegmentOptions& options) {
  RecordingSegmentation result;
  try {
    result.transcript = model::ParsePinyinList(options.transcript);
  } catch (const std::invalid_argument&) {
    std::throw_with_nested(std::invalid_argument("transcript for '" + path + "'"));
  }
  result.clip = ReadAudio(path);
  const EnergySegmenter segmenter(options.segmenter);
  result.segmentation = result.transcript.empty() ? segmenter.Segment(result.clip)
                                                  : segmenter.Segment(result.clip, result.transcript);
  result.timeline = SegmentationTimeline(result.segmentation.syllables, result.transcript,
                                         result.clip.start_ms,
                                         result.clip.start_ms + result.clip.DurationMs(),
                                         options.unknown_phones);
  return result;
}

std::string FormatSegmentationFeatures(const Segmentation& segmentation) {
  const FeatureTrack& track = segmentation.features.track;
  std::vector<bool> inside(track.size(), false);
  for (const SyllableCut& cut : segmentation.syllables) {
    for (size_t k = track.NearestFrame(cut.start_ms); k < track.size(); ++k) {
      if (track.FrameTimeMs(k) > cut.end_ms) break;
      inside[k] = track.FrameTimeMs(k) >= cut.start_ms;
    }
  }
  return FormatFeatureCsv(track, &inside);
}

void WriteFeatureCsv(const std::string& path, const Segmentation& segmentation) {
  io::WriteFileAtomically(path, FormatSegmentationFeatures(segmentation));
}

WaveformEnvelope MakeWaveformEnvelope(const AudioClip& clip, size_t columns) {
  if (columns == 0) throw std::invalid_argument("MakeWaveformEnvelope: need at least one column");
  WaveformEnvelope envelope;
  envelope.start_ms = clip.start_ms;
  envelope.column_ms = clip.DurationMs() / static_cast<double>(columns);
  envelope.min.assign(columns, 0.0f);
  envelope.max.assign(columns, 0.0f);
  const size_t n = clip.samples.size();
  for (size_t c = 0; c < columns && n > 0; ++c) {
    const size_t a = c * n / columns;
    const size_t b = std::max(a + 1, (c + 1) * n / columns);
    const auto [lo, hi] = std::minmax_element(clip.samples.begin() + static_cast<long>(a),
                                              clip.samples.begin() + static_cast<long>(std::min(b, n)));
    envelope.min[c] = *lo;
    envelope.max[c] = *hi;
  }
  return envelope;
}

}  // namespace dvm::audio
