#pragma once
// What the render tests need to know of an MP4, read with libavformat (and libavcodec for
// one frame) directly, independent of dvm's own readers: the streams, every video packet's
// timestamp, the audio stream's exact length, and a decoded frame to compare pixels.

#include <cstdint>
#include <string>
#include <vector>

namespace dvm::testing {

struct ProbedVideo {
  std::vector<std::string> codecs;          // by stream
  std::vector<std::int64_t> video_pts;      // in video_time_base, presentation order
  int time_base_num = 0, time_base_den = 0;
  int frame_rate_num = 0, frame_rate_den = 0;
  int width = 0, height = 0;
  bool has_audio = false;
  int audio_rate_hz = 0;
  std::int64_t audio_samples = 0;  // the stream's duration (edit list applied), samples
};

// Throws std::runtime_error when the file cannot be read.
ProbedVideo ProbeVideo(const std::string& path);

// Frame `index` decoded to packed BGR (width × height × 3 bytes).
std::vector<std::uint8_t> DecodeFrameBgr(const std::string& path, int index);

// Peak signal-to-noise ratio of two equally sized byte images, dB.
double Psnr(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b);

}  // namespace dvm::testing
