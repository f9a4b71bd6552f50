#pragma once
// Frames in: the `FrameSource` seam behind the lip tracker. Three kinds of input, chosen by
// the input string given to OpenFrameSource():
//
//   "clip.mp4", "talk.mpg" …   a recorded file: any container and codec libavformat and
//                              libavcodec read (the best video stream is used);
//   "-"                        standard input, e.g. `ffmpeg -i a.mp4 -f yuv4mpegpipe - | dvm
//                              track -`; a named FIFO is just a path and reads the same way;
//   "v4l2:/dev/video0"         a live V4L2 camera through raw V4L2 ioctls (YUYV or MJPEG,
//                              memory-mapped buffers); `capture_width/height/fps` ask the
//                              driver for a mode, which it may round.
//
// Frames come out as plain bytes (no OpenCV types here): BGR (3 bytes a pixel) or gray,
// rows packed (stride = width × channels), upright as a player shows them: a file whose
// display matrix turns its frames by a multiple of 90° (phones record portrait video as
// landscape frames and a quarter turn), or mirrors them, has them shown so, as ffmpeg does
// by default (any other angle is reported and read as stored); and
// one whose pixels are not square (DV's 720×576 at 16:15, HDV's 1440×1080 at 4:3) has them
// resampled to square pixels (the one dimension stretched), so that a mouth's width and
// height are measured in one unit. The report says so. Interlaced frames (DV, broadcast
// and older camcorder video) are deinterlaced by libavfilter's bwdif, as `ffmpeg -vf bwdif`
// does (read as they are, a moving mouth's two fields comb its edges, which the lip fit
// takes for contours): by default one frame per frame, at its first field's time; with
// Deinterlace::kFields one per field, at twice the frame rate (`frame_index` then counts
// fields: 2 × the frame's position, + 1 for its second field); with kOff as they are, as
// ffmpeg reads them. Only frames flagged interlaced are changed, and the report says so.
//
// Clock. `pts_ms` is the frame's presentation time on the container's clock, from the
// stream's own timestamps, never from counting frames:
//   pts_ms = best_effort_timestamp × time_base × 1000
// with the video stream's time_base (media/av_time.h: TimestampToMs, one conversion for
// both readers). This is the clock dvm::audio's readers use (AudioClip::start_ms is the
// first audio frame's pts × its time base × 1000, and sample i is at start_ms + 1000 i /
// rate), so audio and video times of one file compare directly.
// `stream_start_ms()` is the video stream's start_time on that clock (0 for most files,
// so their first frame is at 0 ms; MPEG-TS and trimmed files start later). A frame
// without a timestamp gets the previous frame's time plus one nominal frame duration
// (stream_start_ms() for the first). A second field (Deinterlace::kFields) is half way to
// the next frame's time. For V4L2 the clock is the driver's buffer timestamp
// (CLOCK_MONOTONIC), relative to the first frame captured.
//
// Damage. A packet the decoder rejects, or a frame it marks corrupt, is counted in the
// report (with a message naming the frame) and skipped; decoding goes on. A file that
// cannot be opened throws std::runtime_error, and so does Next() when not even the first
// packet can be read (through a pipe, an MP4 whose index comes last: the message says how
// to read it); one with no video stream throws std::invalid_argument naming it.
//
// Live. A V4L2 camera is always live: Next() returns the newest frame the driver holds and
// counts the older ones it skipped, and gaps in the driver's sequence numbers count as
// drops too. With `live = true` a file, pipe or FIFO is read the same way: a decoding
// thread keeps at most `live_queue_frames` frames, dropping the oldest when the consumer
// falls behind, so a slow tracker sees current frames and the report says how many it
// missed.
//
//   dvm::media::FrameSourceOptions options;             // BGR, single-threaded decode
//   auto source = dvm::media::OpenFrameSource("talk.mp4", options);
//   dvm::media::VideoFrame frame;
//   while (source->Next(&frame)) { … frame.pixels, frame.pts_ms … }
//   const dvm::media::FrameSourceReport& report = source->report();

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace dvm::media {

enum class PixelFormat { kBgr24, kGray8 };

int ChannelCount(PixelFormat format);

struct VideoFrame {
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::kBgr24;
  std::vector<std::uint8_t> pixels;  // height rows of width × ChannelCount(format) bytes
  long frame_index = 0;              // position in the stream, counting skipped frames too
                                     // (fields with Deinterlace::kFields)
  double pts_ms = 0.0;               // see "Clock" above
};

// What to do with interlaced frames (see the top of this file).
enum class Deinterlace { kFrames, kFields, kOff };

struct FrameSourceOptions {
  PixelFormat format = PixelFormat::kBgr24;
  Deinterlace deinterlace = Deinterlace::kFrames;
  // One decoding thread, so that timing figures compare fairly with `ffmpeg -threads 1`;
  // false lets libavcodec pick its thread count.
  bool single_threaded_decode = true;
  // Files and pipes: decode on a thread and drop frames the consumer is too slow for.
  bool live = false;
  int live_queue_frames = 2;
  // V4L2 capture mode requested from the driver (it may round to the nearest it has).
  int capture_width = 640;
  int capture_height = 480;
  double capture_fps = 25.0;

  bool IsValid(std::string* why) const;
};

struct FrameSourceReport {
  long frames_delivered = 0;
  long frames_damaged = 0;  // rejected or corrupt frames (and packets) skipped
  long frames_dropped = 0;  // live mode: frames skipped because the consumer was behind
  std::vector<std::string> messages;  // the first few reports (damage, notes), one line each

  // Appends a line to `messages`, unless it holds kMaxMessages already.
  void AddMessage(std::string message) {
    if (messages.size() < kMaxMessages) messages.push_back(std::move(message));
  }
  static constexpr size_t kMaxMessages = 20;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Fills `frame` with the next frame; false at the end of the stream. Throws
  // std::runtime_error on an unrecoverable read error.
  virtual bool Next(VideoFrame* frame) = 0;
  virtual const FrameSourceReport& report() const = 0;
  // Nominal frame rate from the container or driver (0 when unknown); of fields with
  // Deinterlace::kFields once they come.
  virtual double nominal_fps() const = 0;
  virtual double stream_start_ms() const = 0;
  // What was opened, for messages ("clip.mp4", "stdin", "v4l2:/dev/video0").
  virtual const std::string& name() const = 0;
  // Frames come in real time (a camera, or a file or pipe read in live mode): a consumer
  // that falls behind loses them.
  virtual bool live() const = 0;
};

// Turns FFmpeg's own console messages off (process-wide): damage is reported through
// FrameSourceReport instead. For command-line programs.
void SilenceLibavLog();

// Opens `input` (see the top of this file). Throws std::invalid_argument for bad options
// or a non-video input, std::runtime_error when it cannot be opened.
std::unique_ptr<FrameSource> OpenFrameSource(const std::string& input,
                                             const FrameSourceOptions& options);

// Each kind by itself (OpenFrameSource chooses among these).
std::unique_ptr<FrameSource> OpenDecodedSource(const std::string& path_or_dash,
                                               const FrameSourceOptions& options);
std::unique_ptr<FrameSource> OpenV4l2Source(const std::string& device,
                                            const FrameSourceOptions& options);
// Runs `inner` on its own thread (see "Live" above); takes ownership.
std::unique_ptr<FrameSource> MakeLiveSource(std::unique_ptr<FrameSource> inner,
                                            int queue_frames);

}  // namespace dvm::media
