#include "media/capture_frames.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "media/av_error.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavutil/frame.h>
}

namespace dvm::media {
namespace {

constexpr AVRational kMicroseconds = {1, 1000000};

}  // namespace

CaptureFrames::CaptureFrames(std::string name, const CaptureLayout& layout, PixelFormat format,
                             Deinterlace deinterlace, double nominal_fps,
                             FrameSourceReport* report)
    : name_(std::move(name)),
      layout_(layout),
      format_(format),
      deinterlace_(deinterlace),
      nominal_fps_(nominal_fps),
      report_(report),
      view_(av_frame_alloc()),
      deinterlaced_(av_frame_alloc()) {
  if (!view_ || !deinterlaced_) throw std::runtime_error("out of memory opening '" + name_ + "'");
  if ((layout_.sequential || layout_.alternate) && layout_.mjpeg) {
    throw std::invalid_argument("'" + name_ + "': fields apart are read from YUYV buffers only");
  }
  if (layout_.mjpeg) {
    const AVCodec* codec = avcodec_find_decoder(AV_CODEC_ID_MJPEG);
    if (codec == nullptr) throw std::runtime_error("no MJPEG decoder in libavcodec");
    decoder_.reset(avcodec_alloc_context3(codec));
    decoded_.reset(av_frame_alloc());
    packet_.reset(av_packet_alloc());
    if (!decoder_ || !decoded_ || !packet_) throw std::runtime_error("out of memory opening '" + name_ + "'");
    decoder_->thread_count = 1;
    ThrowIfAvError(avcodec_open2(decoder_.get(), codec, nullptr), "cannot open the MJPEG decoder");
  }
  if (layout_.woven || layout_.sequential || layout_.alternate) {
    const std::string given =
        layout_.alternate ? std::string("each field of its interlaced frames in a buffer of its own (paired and woven)")
                          : std::string("interlaced frames (") +
                                (layout_.sequential ? "their fields one after the other, woven; " : "") +
                                (layout_.bottom_field_first ? "bottom field first" : "top field first") + ")";
    report_->AddMessage("'" + name_ + "': the camera gives " + given + ": " + DeinterlaceNote(deinterlace_));
    deinterlacer_ = Deinterlacer::For(deinterlace_);
  }
}

CaptureFrames::~CaptureFrames() = default;

void CaptureFrames::Add(const std::uint8_t* bytes, std::size_t bytes_used, long index, double time_ms,
                        std::deque<VideoFrame>* out) {
  AVFrame* picture = nullptr;
  if (!layout_.mjpeg) {
    picture = View(layout_.sequential ? Weave(bytes) : const_cast<std::uint8_t*>(bytes));
  } else {
    packet_->data = const_cast<std::uint8_t*>(bytes);
    packet_->size = static_cast<int>(bytes_used);
    int status = avcodec_send_packet(decoder_.get(), packet_.get());
    if (status >= 0) status = avcodec_receive_frame(decoder_.get(), decoded_.get());
    packet_->data = nullptr;
    packet_->size = 0;
    if (status < 0) {
      ++report_->frames_damaged;
      report_->AddMessage("'" + name_ + "': MJPEG frame " + std::to_string(index) + " did not decode (" +
                              AvErrorText(status) + "): skipped");
      return;
    }
    picture = decoded_.get();
  }
  Send(picture, layout_.bottom_field_first, index, time_ms, out);
  if (picture == view_.get()) {
    view_->data[0] = nullptr;  // borrowed: the driver's buffer goes back to it
  } else {
    av_frame_unref(picture);
  }
}

AVFrame* CaptureFrames::View(std::uint8_t* yuyv) {
  av_frame_unref(view_.get());
  view_->width = layout_.width;
  view_->height = layout_.height;
  view_->format = AV_PIX_FMT_YUYV422;
  view_->data[0] = yuyv;
  view_->linesize[0] = layout_.bytes_per_line;
  return view_.get();
}

// In the buffer the field sent first lies above the other (the top field has the middle
// row of an odd height).
std::uint8_t* CaptureFrames::Weave(const std::uint8_t* bytes) {
  const size_t stride = static_cast<size_t>(layout_.bytes_per_line);
  const int top_rows = (layout_.height + 1) / 2, bottom_rows = layout_.height / 2;
  const bool bottom_first = layout_.bottom_field_first;
  CopyField(bytes + static_cast<size_t>(bottom_first ? bottom_rows : 0) * stride, false);
  CopyField(bytes + static_cast<size_t>(bottom_first ? 0 : top_rows) * stride, true);
  return rewoven_.data();
}

// Even rows are the top field's, odd ones the bottom's.
void CaptureFrames::CopyField(const std::uint8_t* bytes, bool bottom) {
  const size_t stride = static_cast<size_t>(layout_.bytes_per_line);
  rewoven_.resize(stride * static_cast<size_t>(layout_.height));
  for (int y = bottom ? 1 : 0, row = 0; y < layout_.height; y += 2, ++row) {
    std::copy_n(bytes + static_cast<size_t>(row) * stride, stride, rewoven_.data() + static_cast<size_t>(y) * stride);
  }
}

void CaptureFrames::AddField(const std::uint8_t* bytes, bool bottom, long index, double time_ms,
                             std::deque<VideoFrame>* out) {
  if (pending_ && (pending_->bottom == bottom || pending_->index != index)) {
    if (!told_unpaired_) {
      report_->AddMessage("'" + name_ + "': field " + std::to_string(pending_->index) +
                          " came without the other field of its frame (dropped): left out");
      told_unpaired_ = true;
    }
    pending_.reset();
  }
  CopyField(bytes, bottom);
  if (!pending_) {
    pending_ = PendingField{bottom, index, time_ms};
    return;
  }
  const PendingField first = *pending_;
  pending_.reset();
  Send(View(rewoven_.data()), first.bottom, first.index, first.time_ms, out);
  view_->data[0] = nullptr;
}

void CaptureFrames::Send(AVFrame* picture, bool bottom_first, long index, double time_ms,
                         std::deque<VideoFrame>* out) {
  if (deinterlacer_ != nullptr) {
    SendToDeinterlacer(picture, bottom_first, index, time_ms, out);
  } else {
    Deliver(picture, index, time_ms, out);
  }
}

void CaptureFrames::SendToDeinterlacer(AVFrame* picture, bool bottom_first, long index, double time_ms,
                                       std::deque<VideoFrame>* out) {
  picture->interlaced_frame = 1;
  picture->top_field_first = bottom_first ? 0 : 1;
  picture->pts = std::llround(time_ms * 1000.0);
  deinterlacer_->Send(picture, kMicroseconds, index, time_ms);  // copies a borrowed view
  // A second field half way to the next buffer, or half a nominal frame on where the next
  // is not just after it (buffers the driver or the consumer dropped).
  const double frame_ms = nominal_fps_ > 0.0 ? 1000.0 / nominal_fps_ : 40.0;
  long number = 0;
  double at_ms = 0.0;
  while (deinterlacer_->Receive(deinterlaced_.get(), &number, &at_ms, frame_ms, 1.5 * frame_ms)) {
    Deliver(deinterlaced_.get(), number, at_ms, out);
    av_frame_unref(deinterlaced_.get());
  }
}

void CaptureFrames::Deliver(const AVFrame* picture, long index, double time_ms, std::deque<VideoFrame>* out) {
  VideoFrame frame;
  converter_.Convert(picture, format_, &frame);
  frame.frame_index = index;
  frame.pts_ms = time_ms;
  out->push_back(std::move(frame));
}

}  // namespace dvm::media
