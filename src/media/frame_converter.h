#pragma once
// Internal to dvm_media: turns a decoded AVFrame of any pixel format into a VideoFrame's
// packed BGR or gray bytes through libswscale (one cached context per input geometry).

#include <memory>

#include "media/video_reader.h"

struct AVFrame;
struct SwsContext;

namespace dvm::media {

class FrameConverter {
 public:
  FrameConverter();
  ~FrameConverter();
  FrameConverter(const FrameConverter&) = delete;
  FrameConverter& operator=(const FrameConverter&) = delete;

  // Resizes out->pixels as needed; sets width, height and format (not index or time).
  void Convert(const AVFrame* frame, PixelFormat format, VideoFrame* out);

 private:
  struct SwsFreer {
    void operator()(SwsContext* context) const;
  };
  std::unique_ptr<SwsContext, SwsFreer> context_;
};

}  // namespace dvm::media
