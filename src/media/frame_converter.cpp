#include "media/frame_converter.h"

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

void FrameConverter::Convert(const AVFrame* frame, PixelFormat format, VideoFrame* out) {
  const int channels = ChannelCount(format);
  out->width = frame->width;
  out->height = frame->height;
  out->format = format;
  out->pixels.resize(static_cast<size_t>(frame->width) * frame->height * channels);
  const auto source_format = static_cast<AVPixelFormat>(frame->format);
  const bool planar_yuv = source_format == AV_PIX_FMT_YUV420P ||
                          source_format == AV_PIX_FMT_YUVJ420P ||
                          source_format == AV_PIX_FMT_YUV422P ||
                          source_format == AV_PIX_FMT_YUVJ422P ||
                          source_format == AV_PIX_FMT_YUV444P ||
                          source_format == AV_PIX_FMT_YUVJ444P;
  if (format == PixelFormat::kGray8 && planar_yuv) {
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
  // and the fast path's chroma replication would put it on even columns only.
  SwsContext* context = sws_getCachedContext(
      context_.release(), frame->width, frame->height, source_format, frame->width,
      frame->height, target, SWS_BILINEAR | SWS_FULL_CHR_H_INT | SWS_ACCURATE_RND, nullptr,
      nullptr, nullptr);
  context_.reset(context);
  if (context == nullptr) {
    throw std::runtime_error(std::string("cannot convert frames from pixel format ") +
                             std::to_string(frame->format));
  }
  uint8_t* planes[4] = {out->pixels.data(), nullptr, nullptr, nullptr};
  int strides[4] = {frame->width * channels, 0, 0, 0};
  sws_scale(context, frame->data, frame->linesize, 0, frame->height, planes, strides);
}

}  // namespace dvm::media
