#pragma once
// Small fixtures for the frame-source and pipeline tests: a scratch folder removed at the
// end, and y4m streams (what `ffmpeg -f yuv4mpegpipe` writes) made in code.

#include <stdlib.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace dvm::testing {

class ScratchDir {
 public:
  ScratchDir() {
    char pattern[] = "/tmp/dvm_tracking_test_XXXXXX";
    path_ = mkdtemp(pattern);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// 4:2:0 full-range y4m at 25 fps (XCOLORRANGE=FULL, as ffmpeg writes for yuvj sources);
// luma(k, x, y) gives frame k's gray level, chroma is flat.
inline std::string Y4mStream(int width, int height, int frames,
                             const std::function<int(int, int, int)>& luma) {
  std::string out = "YUV4MPEG2 W" + std::to_string(width) + " H" + std::to_string(height) +
                    " F25:1 Ip A1:1 C420jpeg XCOLORRANGE=FULL\n";
  for (int k = 0; k < frames; ++k) {
    out += "FRAME\n";
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) out += static_cast<char>(luma(k, x, y));
    }
    out.append(static_cast<size_t>(width / 2) * (height / 2) * 2, static_cast<char>(128));
  }
  return out;
}

// BGR frames (even sizes) as a 4:2:0 y4m stream at 25 fps, video range (OpenCV's I420
// conversion is BT.601 with Y in 16..235; the header says no range, which means limited).
inline std::string Y4mFromFrames(const std::vector<cv::Mat>& frames) {
  std::string out = "YUV4MPEG2 W" + std::to_string(frames.front().cols) + " H" +
                    std::to_string(frames.front().rows) + " F25:1 Ip A1:1 C420jpeg\n";
  for (const cv::Mat& bgr : frames) {
    cv::Mat yuv;
    cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV_I420);
    out += "FRAME\n";
    out.append(reinterpret_cast<const char*>(yuv.data), yuv.total());
  }
  return out;
}

}  // namespace dvm::testing
