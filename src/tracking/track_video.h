#pragma once
// The whole `dvm track` pipeline as one library call: frames from a FrameSource (file,
// pipe, FIFO or V4L2 camera), the lip tracker on every frame, the track CSV (SPEC §3)
// streamed to disk as it grows (so memory stays flat however long the input) and
// committed atomically at the end, and optionally an MP4 with the fitted template drawn
// on every frame. Frames where the mouth is lost are held (bounded) and tracked backwards
// from where it is found again, except from a live source.
//
//   dvm::tracking::TrackVideoOptions options;
//   options.input = "talk.mp4";
//   options.track_path = "talk.track.csv";
//   options.overlay_path = "talk.overlay.mp4";        // optional
//   dvm::tracking::TrackVideoResult result = dvm::tracking::TrackVideo(options);
//
// CSV columns: frame, time_ms (the frame's timestamp, see media/video_reader.h), width,
// opening, upper, lower (px, SPEC §1), centre_x_px, centre_y_px (the corner line's
// midpoint, image pixels with pixel centres at integer coordinates), angle_rad (corner line,
// clockwise on screen), confidence, status (ok / lost).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "io/curve_csv.h"
#include "media/video_reader.h"

namespace dvm::tracking {

struct MouthRegionPx {
  int x = 0, y = 0, width = 0, height = 0;
};

struct TrackProgress {
  long frames = 0;
  double time_ms = 0.0;
  long lost_frames = 0;
};

struct TrackVideoOptions {
  std::string input;          // path, "-" (stdin), a FIFO, or "v4l2:/dev/video0"
  std::string track_path;     // CSV to write; empty: only return the track
  std::string overlay_path;   // MP4 with the template drawn; empty: none
  bool use_roi = false;       // search the mouth in `roi` instead of below a detected face
  MouthRegionPx roi;
  bool corner_tips = true;    // see FitOptions::corner_tips
  // Tracks run side by side over the same frames, each from the face box (or roi) moved by
  // a px or two (kStartOffsets), 1 to kMaxStarts: each frame reports their mean measures
  // over those that hold the mouth, and the template of the one nearest that mean. A track
  // depends on its start where the lips hardly stand out from the skin (pale lips, a lit
  // upper lip); the mean of several is steadier, at as many times the tracking work.
  int starts = 1;
  // Threads the starts run on, each frame (the calling one among them; at most `starts`).
  // The track is the same whatever the number; 1 keeps to one core, as the speed targets.
  int threads = 1;
  media::FrameSourceOptions source;  // live mode, capture size and fps, threads
  bool keep_frames = true;    // result.track.frames holds every frame (off for long runs)
  // Pixels of the frames held while the mouth is lost, to be tracked backwards once it is
  // found (older ones go out lost); 0 holds none. Live sources never hold.
  size_t hold_bytes = size_t{64} << 20;
  int overlay_crf = 20;
  std::function<void(const TrackProgress&)> progress;  // called every 25 frames

  bool IsValid(std::string* why) const;
};

inline constexpr int kMaxStarts = 9;

struct TrackVideoResult {
  io::Track track;  // parameters and extra columns always; frames when keep_frames
  long frames = 0;
  long lost_frames = 0;
  long backward_frames = 0;  // of the tracked ones, found by tracking backwards
  long implausible_starts = 0;  // starts shaped as no mouth (MouthObservation::implausible_start)
  bool live = false;         // frames came in real time (a camera, or --live)
  media::FrameSourceReport source;  // damaged and dropped frames, messages
  double seconds = 0.0;             // wall time of the whole run
  // Tracking work per frame (fit, colour update, CSV row; not decoding), ms; the largest
  // over all frames, and over the frames fitted from the last one (not searching for the
  // mouth: the face cascade and the start's fit run on the first frame and after a loss).
  double mean_work_ms = 0.0;
  double max_work_ms = 0.0;
  double max_fit_work_ms = 0.0;
};

// Throws std::invalid_argument for bad options or a non-video input, std::runtime_error
// for I/O failures; nothing is left under track_path or overlay_path on failure.
TrackVideoResult TrackVideo(const TrackVideoOptions& options);

// The header of every track dvm writes: parameters and extra columns, no frames.
io::Track EmptyTrack();

// What a person should check in a track besides its counts, one line each naming the
// input: the source's reports (damage, interlacing) and starts from a fit shaped as no
// mouth (check the overlay). `dvm track` prints them; `dvm train` and `dvm batch` print
// them and keep them in the cache with the measurements.
std::vector<std::string> TrackNotes(const std::string& input, const TrackVideoResult& result);

}  // namespace dvm::tracking
