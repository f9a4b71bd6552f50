#include "media/frame_converter.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

extern "C" {
#include <libavutil/frame.h>
#include <libavutil/pixfmt.h>
#include <libswscale/swscale.h>
}

namespace dvm::media {

void FrameConverter::SwsFreer::operator()(SwsContext* context) const { sws_freeContext(context); }

FrameConverter::FrameConverter() = default;
FrameConverter::~FrameConverter() = default;

void SquarePixelSize(int width, int height, int sar_num, int sar_den, int* square_width,
                     int* square_height) {
  *square_width = width;
  *square_height = height;
  if (sar_num <= 0 || sar_den <= 0 || sar_num == sar_den) return;
  const double ratio = static_cast<double>(sar_num) / sar_den;
  auto even = [](double v) { return 2 * static_cast<int>(std::lround(0.5 * v)); };
  if (ratio > 1.0) {
    *square_width = std::max(width, even(width * ratio));
  } else {
    *square_height = std::max(height, even(height / ratio));
  }
}

void FrameConverter::Convert(const AVFrame* frame, PixelFormat format, VideoFrame* out, int width,
                             int height) {
  const int channels = ChannelCount(format);
  if (width <= 0 || height <= 0) {
    width = frame->width;
    height = frame->height;
  }
  const bool resample = width != frame->width || height != frame->height;
  out->width = width;
  out->height = height;
  out->format = format;
  out->pixels.resize(static_cast<size_t>(width) * height * channels);
  const auto source_format = static_cast<AVPixelFormat>(frame->format);
  const bool planar_yuv = source_format == AV_PIX_FMT_YUV420P ||
                          source_format == AV_PIX_FMT_YUVJ420P ||
                          source_format == AV_PIX_FMT_YUV422P ||
                          source_format == AV_PIX_FMT_YUVJ422P ||
                          source_format == AV_PIX_FMT_YUV444P ||
                          source_format == AV_PIX_FMT_YUVJ444P;
  if (format == PixelFormat::kGray8 && planar_yuv && !resample) {
    // The luma plane is the gray image, expanded from video range (16..235) unless the
    // source is full range already.
    const bool full_range = frame->color_range == AVCOL_RANGE_JPEG ||
                            source_format == AV_PIX_FMT_YUVJ420P ||
                            source_format == AV_PIX_FMT_YUVJ422P ||
                            source_format == AV_PIX_FMT_YUVJ444P;
    uint8_t lut[256];
    for (int v = 0; v < 256; ++v) {
      const int g = full_range ? v : ((v - 16) * 255 + 109) / 219;
      lut[v] = static_cast<uint8_t>(g < 0 ? 0 : (g > 255 ? 255 : g));
    }
    for (int y = 0; y < frame->height; ++y) {
      const uint8_t* from = frame->data[0] + static_cast<size_t>(y) * frame->linesize[0];
      uint8_t* to = out->pixels.data() + static_cast<size_t>(y) * frame->width;
      for (int x = 0; x < frame->width; ++x) to[x] = lut[from[x]];
    }
    return;
  }
  const AVPixelFormat target = format == PixelFormat::kBgr24 ? AV_PIX_FMT_BGR24 : AV_PIX_FMT_GRAY8;
  // Full horizontal chroma interpolation: the lip/skin boundary is mostly a chroma edge,
  // and the fast path's chroma replication would put it on even columns only. Without
  // SWS_ACCURATE_RND (±1 in the last bit) swscale keeps its SIMD paths: 5× faster.
  // Resampled (non-square pixels), bicubic: what a player shows.
  SwsContext* context = sws_getCachedContext(
      context_.release(), frame->width, frame->height, source_format, width, height, target,
      (resample ? SWS_BICUBIC : SWS_BILINEAR) | SWS_FULL_CHR_H_INT, nullptr, nullptr, nullptr);
  // (A new geometry or format may get a new context at the old address: compare them.)
  const bool fresh = frame->width != details_width_ || frame->height != details_height_ ||
                     frame->format != details_format_ || static_cast<int>(target) != details_target_ ||
                     width != details_out_width_ || height != details_out_height_;
  details_width_ = frame->width;
  details_height_ = frame->height;
  details_out_width_ = width;
  details_out_height_ = height;
  details_format_ = frame->format;
  details_target_ = static_cast<int>(target);
  context_.reset(context);
  if (context == nullptr) {
    throw std::runtime_error(std::string("cannot convert frames from pixel format ") +
                             std::to_string(frame->format));
  }
  // swscale reads only the pixel format: a plain yuv420p frame tagged full range (a y4m
  // stream with XCOLORRANGE=FULL, many phone videos) or BT.709 must be told so.
  const bool j_format = source_format == AV_PIX_FMT_YUVJ420P ||
                        source_format == AV_PIX_FMT_YUVJ422P ||
                        source_format == AV_PIX_FMT_YUVJ444P;
  const int range = j_format || frame->color_range == AVCOL_RANGE_JPEG ? 1 : 0;
  const int matrix = frame->colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709 : SWS_CS_DEFAULT;
  if (fresh || range != details_range_ || matrix != details_matrix_) {
    int* inverse_table = nullptr;
    int* table = nullptr;
    int source_range = 0, target_range = 0, brightness = 0, contrast = 0, saturation = 0;
    if (sws_getColorspaceDetails(context, &inverse_table, &source_range, &table, &target_range,
                                 &brightness, &contrast, &saturation) >= 0) {
      sws_setColorspaceDetails(context, sws_getCoefficients(matrix), range, table, target_range,
                               brightness, contrast, saturation);
    }
    details_range_ = range;
    details_matrix_ = matrix;
  }
  // swscale's SIMD converters may write a little past the last pixel: convert into a
  // buffer with room to spare, then copy the picture out.
  const size_t bytes = out->pixels.size();
  constexpr size_t kSlackBytes = 256;
  if (scratch_.size() < bytes + kSlackBytes) scratch_.resize(bytes + kSlackBytes);
  uint8_t* planes[4] = {scratch_.data(), nullptr, nullptr, nullptr};
  int strides[4] = {width * channels, 0, 0, 0};
  sws_scale(context, frame->data, frame->linesize, 0, frame->height, planes, strides);
  std::memcpy(out->pixels.data(), scratch_.data(), bytes);
}

}  // namespace dvm::media
