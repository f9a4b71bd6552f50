#include "tracking/track_video.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include <opencv2/core.hpp>

#include "io/atomic_file.h"
#include "media/video_writer.h"
#include "tracking/lane_pool.h"
#include "tracking/lip_tracker.h"
#include "tracking/overlay.h"

namespace dvm::tracking {
namespace {

// Rows are formatted (by io::FormatTrack, the one track formatter) and written in chunks,
// so a long input never holds its whole track in memory.
constexpr size_t kChunkFrames = 256;

io::TrackFrame RowOf(const media::VideoFrame& frame, const MouthObservation& seen) {
  io::TrackFrame row;
  row.frame = frame.frame_index;
  row.time_ms = frame.pts_ms;
  row.values = {seen.measures.width_px, seen.measures.opening_px, seen.measures.upper_px, seen.measures.lower_px};
  row.extra = {seen.lips.centre_x_px, seen.lips.centre_y_px, seen.lips.angle_rad};
  row.confidence = seen.confidence;
  row.ok = seen.ok;
  return row;
}

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

class TrackCsvStream {
 public:
  explicit TrackCsvStream(const std::string& path) : chunk_(EmptyTrack()) {
    if (!path.empty()) file_.emplace(path);
  }

  void Add(const io::TrackFrame& frame) {
    if (!file_) return;
    chunk_.frames.push_back(frame);
    if (chunk_.frames.size() >= kChunkFrames) Flush();
  }

  void Commit() {
    if (!file_) return;
    Flush();
    if (!header_written_) file_->stream() << io::FormatTrack(chunk_);
    file_->Commit();
  }

 private:
  void Flush() {
    if (chunk_.frames.empty()) return;
    std::string text = io::FormatTrack(chunk_);
    if (header_written_) text.erase(0, text.find('\n') + 1);
    header_written_ = true;
    file_->stream() << text;
    chunk_.frames.clear();
  }

  std::optional<io::AtomicFile> file_;
  io::Track chunk_;
  bool header_written_ = false;
};

class OverlayStream {
 public:
  // At `source`'s frame rate when the first frame comes (one per field, if it gives fields).
  OverlayStream(const std::string& path, int crf, const media::FrameSource& source)
      : path_(path), crf_(crf), source_(source) {}

  void Add(const media::VideoFrame& frame, const MouthObservation& seen) {
    if (path_.empty()) return;
    if (!writer_) Open(frame);
    // H.264 4:2:0 wants even sizes: an odd last row or column is dropped.
    canvas_.width = frame.width & ~1;
    canvas_.height = frame.height & ~1;
    canvas_.format = media::PixelFormat::kBgr24;
    canvas_.pixels.resize(static_cast<size_t>(canvas_.width) * canvas_.height * 3);
    const cv::Mat source(frame.height, frame.width, CV_8UC3, const_cast<uint8_t*>(frame.pixels.data()));
    cv::Mat canvas(canvas_.height, canvas_.width, CV_8UC3, canvas_.pixels.data());
    source(cv::Rect(0, 0, canvas_.width, canvas_.height)).copyTo(canvas);
    DrawTemplate(seen.lips, seen.ok, &canvas, &seen.measures);
    writer_->Write(canvas_);
  }

  void Commit() {
    if (!writer_) return;
    writer_->Finish();
    file_->Commit();
  }

 private:
  void Open(const media::VideoFrame& frame) {
    media::VideoWriterOptions options;
    options.width = frame.width & ~1;
    options.height = frame.height & ~1;
    const double fps = source_.nominal_fps();
    options.frame_rate = media::FrameRateFromFps(fps > 0.0 ? fps : 25.0);
    options.crf = crf_;
    file_.emplace(path_);
    writer_ = std::make_unique<media::VideoWriter>(file_->stream(), options, nullptr, path_);
  }

  std::string path_;
  int crf_;
  const media::FrameSource& source_;
  std::optional<io::AtomicFile> file_;
  std::unique_ptr<media::VideoWriter> writer_;
  media::VideoFrame canvas_;
};

// The ensemble's starts (TrackVideoOptions::starts): the face box as found, then moved by
// 2 px along each axis, then diagonally. On the faces clips the opening's r with the
// landmark net ranged 0.32–0.77 (pcavs_00015) and 0.27–0.60 (pcavs_741400104) over these
// nine; the mean of the first five reached 0.69 and 0.58.
const std::array<cv::Point, kMaxStarts> kStartOffsets = {
    {{0, 0}, {-2, 0}, {2, 0}, {0, -2}, {0, 2}, {-2, -2}, {2, 2}, {-2, 2}, {2, -2}}};

// One frame as the ensemble saw it: the mean measures and confidence over the tracks that
// hold the mouth, the template (and so centre and angle) of the one nearest that mean, and
// the first track's status (which the holding and searching follow).
MouthObservation Combine(const std::vector<MouthObservation>& seen) {
  MouthObservation combined = seen.front();
  if (seen.size() == 1 || !combined.ok) return combined;
  MouthMeasures mean;
  double confidence = 0.0;
  int count = 0;
  for (const MouthObservation& s : seen) {
    if (!s.ok) continue;
    mean.width_px += s.measures.width_px;
    mean.opening_px += s.measures.opening_px;
    mean.upper_px += s.measures.upper_px;
    mean.lower_px += s.measures.lower_px;
    confidence += s.confidence;
    ++count;
  }
  if (count == 0) return combined;
  mean.width_px /= count;
  mean.opening_px /= count;
  mean.upper_px /= count;
  mean.lower_px /= count;
  auto distance = [&mean](const MouthMeasures& m) {
    return std::abs(m.width_px - mean.width_px) + std::abs(m.opening_px - mean.opening_px) +
           std::abs(m.upper_px - mean.upper_px) + std::abs(m.lower_px - mean.lower_px);
  };
  const MouthObservation* nearest = nullptr;
  for (const MouthObservation& s : seen) {
    if (s.ok && (nearest == nullptr || distance(s.measures) < distance(nearest->measures))) nearest = &s;
  }
  combined.lips = nearest->lips;
  combined.measures = mean;
  combined.confidence = confidence / count;
  return combined;
}

// A region given for the mouth must lie in the frames: one beyond them (coordinates from a
// larger copy of the video, say) left every frame lost with no word why.
void CheckRoiInFrame(const MouthRegionPx& roi, const media::VideoFrame& frame, const std::string& name) {
  if (roi.x + roi.width <= frame.width && roi.y + roi.height <= frame.height) return;
  throw std::runtime_error("'" + name + "': the mouth region " + std::to_string(roi.x) + "," + std::to_string(roi.y) +
                           "," + std::to_string(roi.width) + "," + std::to_string(roi.height) +
                           " (x,y,w,h) reaches beyond its " + std::to_string(frame.width) + "×" +
                           std::to_string(frame.height) + " frames");
}

}  // namespace

io::Track EmptyTrack() {
  io::Track track;
  track.parameters = {"width", "opening", "upper", "lower"};
  track.extra_columns = {"centre_x_px", "centre_y_px", "angle_rad"};
  return track;
}

std::vector<std::string> TrackNotes(const std::string& input, const TrackVideoResult& result) {
  std::vector<std::string> notes = result.source.messages;
  if (result.implausible_starts > 0) {
    char bounds[128];
    std::snprintf(bounds, sizeof bounds,
                  "lips thinner than %g of its width or thicker than %g, or a lower lip thinner than %g",
                  kThinnestStartLips, kThickestStartLips, kThinnestStartLowerLip);
    notes.push_back("'" + input + "': the track started " +
                    (result.implausible_starts == 1 ? std::string("once")
                                                    : std::to_string(result.implausible_starts) + " times") +
                    " from a fit shaped as no mouth is (" + bounds +
                    "), none better being found: on pale lips it may follow the dark line between them, "
                    "not the lips; check the overlay (dvm track --overlay)");
  }
  return notes;
}

bool TrackVideoOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (input.empty()) return fail("no input given");
  if (use_roi && (roi.width < 8 || roi.height < 6 || roi.x < 0 || roi.y < 0)) {
    return fail("roi must lie in the frame and be at least 8×6 px");
  }
  if (overlay_crf < 0 || overlay_crf > 51) return fail("overlay crf must be in 0..51");
  if (starts < 1 || starts > kMaxStarts) return fail("starts must be in 1.." + std::to_string(kMaxStarts));
  if (threads < 1 || threads > kMaxStarts) return fail("threads must be in 1.." + std::to_string(kMaxStarts));
  return source.IsValid(why);
}

TrackVideoResult TrackVideo(const TrackVideoOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("track options: " + why);
  const auto started = std::chrono::steady_clock::now();
  media::FrameSourceOptions source_options = options.source;
  source_options.format = media::PixelFormat::kBgr24;
  std::unique_ptr<media::FrameSource> source = media::OpenFrameSource(options.input, source_options);

  TrackerOptions tracker_options;
  tracker_options.fit.corner_tips = options.corner_tips;
  if (options.use_roi) {
    tracker_options.roi = cv::Rect(options.roi.x, options.roi.y, options.roi.width, options.roi.height);
  }
  // The starts share this thread's face cascade, and find each frame's face once.
  std::vector<LipTracker> trackers;
  for (int k = 0; k < options.starts; ++k) {
    tracker_options.start_offset_px = kStartOffsets[static_cast<size_t>(k)];
    trackers.emplace_back(tracker_options);
  }
  LanePool lanes(std::min(options.threads, options.starts));
  TrackCsvStream csv(options.track_path);
  OverlayStream overlay(options.overlay_path, options.overlay_crf, *source);

  TrackVideoResult result;
  result.track = EmptyTrack();
  double work_ms = 0.0;
  auto emit = [&](const media::VideoFrame& frame, const std::vector<MouthObservation>& each) {
    const MouthObservation seen = Combine(each);
    const io::TrackFrame row = RowOf(frame, seen);
    csv.Add(row);
    overlay.Add(frame, seen);
    if (options.keep_frames) result.track.frames.push_back(row);
    if (!seen.ok) ++result.lost_frames;
  };
  // The frames since the mouth was last seen (a face the cascade misses: turned, partly
  // hidden, coming into view), with what the tracker saw (lost), up to hold_bytes of
  // pixels; once it is found they are tracked backwards from there. A live source's frames
  // go out as they come.
  const bool hold = options.hold_bytes > 0 && !source->live();
  std::deque<std::pair<media::VideoFrame, std::vector<MouthObservation>>> held;
  size_t held_bytes = 0;
  auto emit_held = [&] {
    for (const auto& [held_frame, held_seen] : held) emit(held_frame, held_seen);
    held.clear();
    held_bytes = 0;
  };
  // One frame through `with` (a tracker, or its backward copy).
  auto track = [](LipTracker& with, media::VideoFrame& from) {
    return with.Track(cv::Mat(from.height, from.width, CV_8UC3, from.pixels.data()));
  };
  // One frame's tracking work (every track's, or one backward copy's), since `start`.
  auto count_work = [&](std::chrono::steady_clock::time_point start, bool searched) {
    const double ms = MillisecondsSince(start);
    work_ms += ms;
    result.max_work_ms = std::max(result.max_work_ms, ms);
    if (!searched) result.max_fit_work_ms = std::max(result.max_fit_work_ms, ms);
  };
  media::VideoFrame frame;
  std::vector<MouthObservation> seen(trackers.size());
  while (source->Next(&frame)) {
    if (result.frames == 0 && options.use_roi) CheckRoiInFrame(options.roi, frame, source->name());
    // The frame through every track, timed as work.
    const auto start = std::chrono::steady_clock::now();
    lanes.Run(static_cast<int>(trackers.size()), [&](int k) { seen[k] = track(trackers[k], frame); });
    const bool searched = std::any_of(seen.begin(), seen.end(), [](const MouthObservation& s) { return s.searched; });
    count_work(start, searched);
    if (seen.front().implausible_start) ++result.implausible_starts;
    if (seen.front().ok && !held.empty()) {
      // Backwards from here, on a copy of each track that holds the mouth as this frame
      // left it, until its first poor fit (the forward tracker counts several before it
      // calls the mouth lost); the frames before that stay lost.
      for (size_t k = 0; k < trackers.size(); ++k) {
        if (!seen[k].ok) continue;
        LipTracker backward = trackers[k];
        for (auto it = held.rbegin(); it != held.rend(); ++it) {
          const auto back_start = std::chrono::steady_clock::now();
          const MouthObservation back = track(backward, it->first);
          count_work(back_start, back.searched);
          if (!back.ok || back.confidence < tracker_options.lost_confidence) break;
          it->second[k] = back;
          if (k == 0) ++result.backward_frames;
        }
      }
      emit_held();
    }
    if (seen.front().ok || !hold) {
      emit(frame, seen);
    } else {
      held.emplace_back(frame, seen);
      held_bytes += frame.pixels.size();
      while (held_bytes > options.hold_bytes) {
        emit(held.front().first, held.front().second);
        held_bytes -= held.front().first.pixels.size();
        held.pop_front();
      }
    }
    ++result.frames;
    if (options.progress && result.frames % 25 == 0) {
      options.progress({result.frames, frame.pts_ms, result.lost_frames});
    }
  }
  emit_held();
  result.source = source->report();
  result.live = source->live();
  if (result.frames == 0) {
    throw std::runtime_error("'" + source->name() + "': no video frame could be decoded");
  }
  csv.Commit();
  overlay.Commit();
  result.mean_work_ms = work_ms / static_cast<double>(result.frames);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace dvm::tracking
