#pragma once
// Frames out: H.264 video (libx264 through libavcodec, constant-quality CRF) with an
// optional mono AAC audio track, muxed into MP4 by libavformat.
//
// Clock. Frame i (counting from 0 in the order given to Write) has pts = i in the time
// base 1/fps, so it shows at exactly FrameRate::FrameTimeMs(i); there are no B-frames, so
// decode order is presentation order. Audio sample k shows at k / sample_rate_hz s, on
// the same clock: both streams start at 0.
//
// Output. The MP4 goes to any seekable std::ostream (the muxer writes its index at the
// end and patches sizes), normally an io::AtomicFile's stream, so a failed or abandoned
// write never leaves a partial file under the target name. Nothing is complete until
// Finish() returns. With `threads = 1` (the default) the same frames give the same bytes.
//
//   dvm::media::VideoWriterOptions options;   // 640×480, 25 fps, CRF 23
//   dvm::io::AtomicFile file("out.mp4");
//   dvm::media::VideoWriter writer(file.stream(), options, &audio, "out.mp4");
//   for (const dvm::media::VideoFrame& frame : frames) writer.Write(frame);
//   writer.Finish();
//   file.Commit();

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "media/video_reader.h"

namespace dvm::media {

// A frame rate as the exact ratio num / den frames per second (25/1, 30000/1001).
struct FrameRate {
  int num = 25;
  int den = 1;

  double fps() const { return static_cast<double>(num) / den; }
  // The presentation time of frame `index`: index × den / num s, in ms.
  double FrameTimeMs(long index) const;
  bool IsValid(std::string* why) const;
};

// 25 → 25/1; 29.97 → 30000/1001 (the NTSC rates); anything else the nearest ratio with a
// denominator up to 1000. Throws std::invalid_argument unless 0 < fps <= 1000.
FrameRate FrameRateFromFps(double fps);

// Mono audio to mux: float samples in [-1, 1] at sample_rate_hz.
struct AudioTrack {
  std::vector<float> samples;
  int sample_rate_hz = 0;

  double duration_ms() const;
};

struct VideoWriterOptions {
  int width = 640;   // even: H.264 4:2:0 needs it
  int height = 480;  // even
  FrameRate frame_rate;
  int crf = 23;                    // x264 constant rate factor, 0 (lossless) .. 51
  std::string preset = "veryfast";  // x264 speed/size trade-off: ultrafast … veryslow
  int threads = 1;                 // encoder threads; 1 gives byte-identical files
  int audio_bitrate_bps = 96000;

  bool IsValid(std::string* why) const;
};

class VideoWriter {
 public:
  // `out` must be seekable and outlive the writer; `audio` (may be null: no audio track)
  // is copied. `name` names the output in error messages. Throws std::invalid_argument
  // for bad options or an empty audio track, std::runtime_error when the encoder cannot
  // be opened.
  VideoWriter(std::ostream& out, const VideoWriterOptions& options,
              const AudioTrack* audio = nullptr, std::string name = "video");
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Encodes the next frame (BGR or gray, options.width × options.height; its frame_index
  // and pts_ms are ignored: the frame's position sets its time). Throws
  // std::invalid_argument for a frame of the wrong size, std::runtime_error on I/O errors.
  void Write(const VideoFrame& frame);

  // Encodes the rest of the audio (all of it, even past the last frame), drains the
  // encoders and writes the MP4 index. Call once, after the last frame.
  void Finish();

  long frames_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dvm::media
