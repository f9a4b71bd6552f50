#pragma once
// Internal to dvm_media: turns a decoded AVFrame of any pixel format into a VideoFrame's
// packed BGR or gray bytes through libswscale (one cached context per input geometry).

#include <cstdint>
#include <memory>
#include <vector>

#include "media/video_reader.h"

struct AVFrame;
struct SwsContext;

namespace dvm::media {

// The size at which a `width`×`height` picture of pixels `sar_num`:`sar_den` as wide as
// they are tall shows with square pixels: the one dimension stretched (never shrunk, so no
// detail is lost), rounded to an even number. The size itself when the pixels are square
// or their shape unknown (a ratio ≤ 0).
void SquarePixelSize(int width, int height, int sar_num, int sar_den, int* square_width,
                     int* square_height);

class FrameConverter {
 public:
  FrameConverter();
  ~FrameConverter();
  FrameConverter(const FrameConverter&) = delete;
  FrameConverter& operator=(const FrameConverter&) = delete;

  // Resizes out->pixels as needed; sets width, height and format (not index or time).
  // With `width` and `height` given (> 0), the picture is resampled to that size (see
  // SquarePixelSize), else it keeps the frame's own.
  void Convert(const AVFrame* frame, PixelFormat format, VideoFrame* out, int width = 0,
               int height = 0);

 private:
  struct SwsFreer {
    void operator()(SwsContext* context) const;
  };
  std::unique_ptr<SwsContext, SwsFreer> context_;
  std::vector<std::uint8_t> scratch_;  // the converted picture with slack after it
  // The colour details last given to context_ (range, matrix), to set them only on change.
  int details_range_ = -1;
  int details_matrix_ = -1;
  int details_width_ = -1, details_height_ = -1, details_format_ = -1, details_target_ = -1;
  int details_out_width_ = -1, details_out_height_ = -1;
};

}  // namespace dvm::media
