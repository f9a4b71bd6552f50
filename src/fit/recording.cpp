#include "fit/recording.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/normalisation.h"
#include "model/pinyin.h"

namespace dvm::fit {

bool Recording::ValidAt(size_t parameter, size_t frame) const {
  return valid[frame] && std::isfinite(values_mw[parameter][frame]);
}

long Recording::ValidCount() const {
  long count = 0;
  for (size_t p = 0; p < values_mw.size(); ++p) {
    for (size_t i = 0; i < times_ms.size(); ++i) count += ValidAt(p, i) ? 1 : 0;
  }
  return count;
}

Recording MakeRecording(const std::string& name, const io::Track& track,
                        const model::Timeline& timeline,
                        const std::vector<std::string>& parameters) {
  model::ValidateTimeline(timeline);
  auto column_of = [&](const std::string& parameter) {
    auto it = std::find(track.parameters.begin(), track.parameters.end(), parameter);
    if (it == track.parameters.end()) {
      throw std::invalid_argument("the track has no '" + parameter + "' column");
    }
    return static_cast<size_t>(it - track.parameters.begin());
  };
  const size_t width_column = column_of("width");
  std::vector<size_t> columns;
  for (const std::string& p : parameters) columns.push_back(column_of(p));

  Recording r;
  r.name = name;
  r.timeline = timeline;
  std::vector<double> width_px;
  for (size_t i = 0; i < track.frames.size(); ++i) {
    const io::TrackFrame& f = track.frames[i];
    if (!std::isfinite(f.time_ms) || (i > 0 && f.time_ms < track.frames[i - 1].time_ms)) {
      throw std::invalid_argument("track frame " + std::to_string(f.frame) +
                                  ": time is not finite or goes backwards");
    }
    r.times_ms.push_back(f.time_ms);
    r.valid.push_back(f.ok);
    width_px.push_back(f.values[width_column]);
  }
  if (std::find(r.valid.begin(), r.valid.end(), true) == r.valid.end()) {
    throw std::invalid_argument("no frame of the track is valid (every frame is lost)");
  }
  if (model::SpeechPhones(timeline).empty()) {
    throw std::invalid_argument("the labels hold no speech phone");
  }
  r.mw0_px = model::NeutralMouthWidthPx(r.times_ms, width_px, r.valid, timeline);
  r.values_mw.resize(parameters.size());
  for (size_t p = 0; p < parameters.size(); ++p) {
    r.values_mw[p].reserve(track.frames.size());
    for (const io::TrackFrame& f : track.frames) {
      r.values_mw[p].push_back(f.values[columns[p]] / r.mw0_px);
    }
  }
  return r;
}

bool HasOnlyFinals(const Recording& recording) {
  const auto& finals = model::FinalVisemes();
  bool any = false;
  for (const model::Phone& p : recording.timeline.phones) {
    if (model::IsSilence(p.viseme)) continue;
    if (std::find(finals.begin(), finals.end(), p.viseme) == finals.end()) return false;
    any = true;
  }
  return any;
}

std::vector<std::string> RecordingVisemes(const Recording& recording) {
  std::vector<std::string> visemes;
  for (const model::Phone& p : recording.timeline.phones) {
    if (model::IsSilence(p.viseme)) continue;
    if (std::find(visemes.begin(), visemes.end(), p.viseme) == visemes.end()) {
      visemes.push_back(p.viseme);
    }
  }
  return visemes;
}

}  // namespace dvm::fit
