// Live capture from a V4L2 camera with raw ioctls (no libavdevice on Debian's build
// machines): memory-mapped streaming buffers, YUYV (converted by libswscale) or MJPEG
// (decoded by libavcodec), woven interlaced buffers deinterlaced (see capture_frames.h).
// Next() always hands out the newest buffer the driver holds; older ready buffers are
// returned to the driver unused and counted as dropped, and gaps in the driver's sequence
// numbers (frames it lost itself) are counted too.

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <deque>
#include <memory>
#include <stdexcept>
#include <vector>

#include "media/capture_frames.h"
#include "media/video_reader.h"

namespace dvm::media {
namespace {

constexpr int kBufferCount = 4;
constexpr int kFrameTimeoutMs = 3000;

int RetryIoctl(int fd, unsigned long request, void* argument) {
  int status;
  do {
    status = ioctl(fd, request, argument);
  } while (status == -1 && errno == EINTR);
  return status;
}

class V4l2Source final : public FrameSource {
 public:
  V4l2Source(const std::string& device, const FrameSourceOptions& options)
      : device_(device), name_("v4l2:" + device), format_(options.format) {
    fd_ = open(device.c_str(), O_RDWR | O_NONBLOCK);
    if (fd_ < 0) Fail("cannot open camera");
    try {
      Configure(options);
      MapBuffers();
      StartStreaming();
    } catch (...) {
      Release();
      throw;
    }
  }

  ~V4l2Source() override { Release(); }

  bool Next(VideoFrame* out) override {
    while (ready_.empty()) NextBuffer();
    *out = std::move(ready_.front());
    ready_.pop_front();
    ++report_.frames_delivered;
    return true;
  }

  const FrameSourceReport& report() const override { return report_; }
  double nominal_fps() const override { return frames_->gives_fields() ? 2.0 * fps_ : fps_; }
  double stream_start_ms() const override { return 0.0; }
  const std::string& name() const override { return name_; }
  bool live() const override { return true; }

 private:
  // Waits for the newest buffer and converts it into ready_ (nothing when it had to be
  // skipped, or while the deinterlacer holds it). Fields in buffers of their own are each
  // converted: a frame needs both.
  void NextBuffer() {
    v4l2_buffer newest{};
    bool have = false;
    while (!have) {
      pollfd waiting{fd_, POLLIN, 0};
      const int ready = poll(&waiting, 1, kFrameTimeoutMs);
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) Fail("cannot wait for a frame");
      if (ready == 0) {
        throw std::runtime_error("'" + name_ + "': no frame for " +
                                 std::to_string(kFrameTimeoutMs) + " ms");
      }
      // Take every ready buffer; keep the newest, give the rest straight back.
      while (true) {
        v4l2_buffer buffer{};
        buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        buffer.memory = V4L2_MEMORY_MMAP;
        if (RetryIoctl(fd_, VIDIOC_DQBUF, &buffer) < 0) {
          if (errno == EAGAIN) break;
          Fail("cannot dequeue a frame");
        }
        if (alternate_) {
          Convert(buffer);
          Requeue(&buffer);
          have = true;
          continue;
        }
        if (have) {
          ++report_.frames_dropped;
          Requeue(&newest);
        }
        newest = buffer;
        have = true;
      }
    }
    if (alternate_) return;
    Convert(newest);
    Requeue(&newest);
  }

  void Convert(const v4l2_buffer& buffer) {
    CountSequenceGap(buffer.sequence);
    const double time_ms = static_cast<double>(buffer.timestamp.tv_sec) * 1000.0 +
                           static_cast<double>(buffer.timestamp.tv_usec) / 1000.0;
    if (first_time_ms_ < 0) first_time_ms_ = time_ms;
    const auto* bytes = static_cast<const uint8_t*>(buffers_[buffer.index].start);
    const long index = static_cast<long>(buffer.sequence - first_sequence_);
    if ((buffer.flags & V4L2_BUF_FLAG_ERROR) != 0) {
      ++report_.frames_damaged;
      report_.AddMessage("'" + name_ + "': frame " + std::to_string(buffer.sequence) +
                         " flagged as damaged by the driver: skipped");
    } else if (alternate_) {
      frames_->AddField(bytes, buffer.field == V4L2_FIELD_BOTTOM, index, time_ms - first_time_ms_, &ready_);
    } else {
      frames_->Add(bytes, buffer.bytesused, index, time_ms - first_time_ms_, &ready_);
    }
  }

  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error("'" + name_ + "': " + what + ": " + std::strerror(errno));
  }

  void Configure(const FrameSourceOptions& options) {
    v4l2_capability capability{};
    if (RetryIoctl(fd_, VIDIOC_QUERYCAP, &capability) < 0) Fail("not a V4L2 device");
    const uint32_t caps = (capability.capabilities & V4L2_CAP_DEVICE_CAPS) != 0
                              ? capability.device_caps
                              : capability.capabilities;
    if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0 || (caps & V4L2_CAP_STREAMING) == 0) {
      throw std::invalid_argument("'" + name_ + "' cannot stream video capture");
    }
    v4l2_format format{};
    format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    format.fmt.pix.width = static_cast<uint32_t>(options.capture_width);
    format.fmt.pix.height = static_cast<uint32_t>(options.capture_height);
    format.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
    format.fmt.pix.field = V4L2_FIELD_NONE;
    if (RetryIoctl(fd_, VIDIOC_S_FMT, &format) < 0) Fail("cannot set the capture format");
    if (format.fmt.pix.pixelformat != V4L2_PIX_FMT_YUYV) {
      format.fmt.pix.pixelformat = V4L2_PIX_FMT_MJPEG;
      if (RetryIoctl(fd_, VIDIOC_S_FMT, &format) < 0 ||
          format.fmt.pix.pixelformat != V4L2_PIX_FMT_MJPEG) {
        throw std::invalid_argument("'" + name_ + "' offers neither YUYV nor MJPEG");
      }
    }
    CaptureLayout layout;
    layout.mjpeg = format.fmt.pix.pixelformat == V4L2_PIX_FMT_MJPEG;
    layout.width = static_cast<int>(format.fmt.pix.width);
    layout.height = static_cast<int>(format.fmt.pix.height);
    layout.bytes_per_line = static_cast<int>(format.fmt.pix.bytesperline);
    ReadFieldOrder(format.fmt.pix.field, &layout);

    v4l2_streamparm parameters{};
    parameters.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    parameters.parm.capture.timeperframe.numerator = 1000;
    parameters.parm.capture.timeperframe.denominator =
        static_cast<uint32_t>(std::lround(options.capture_fps * 1000.0));
    fps_ = options.capture_fps;
    // A frame's period, also under V4L2_FIELD_ALTERNATE, where the fields come twice as
    // often: so the kernel's reference driver vivid times its buffers (its capture period
    // is timeperframe halved in that mode), and both fields of a frame share its sequence
    // number, which CountSequenceGap counts in frames.
    if (RetryIoctl(fd_, VIDIOC_S_PARM, &parameters) == 0 &&
        parameters.parm.capture.timeperframe.numerator > 0) {
      fps_ = static_cast<double>(parameters.parm.capture.timeperframe.denominator) /
             parameters.parm.capture.timeperframe.numerator;
    }
    alternate_ = layout.alternate;
    frames_ = std::make_unique<CaptureFrames>(name_, layout, format_, options.deinterlace, fps_, &report_);
  }

  // What the driver answered for the progressive frames asked of it. Woven fields
  // (analogue capture cards) are deinterlaced; V4L2_FIELD_INTERLACED leaves their order to
  // the video standard: M/NTSC (525 lines) sends the bottom field first, the others the top.
  // Fields one above the other or in buffers of their own (YUYV) are woven, then
  // deinterlaced; MJPEG ones are read as they come.
  void ReadFieldOrder(uint32_t field, CaptureLayout* layout) {
    switch (field) {
      case V4L2_FIELD_SEQ_TB:
      case V4L2_FIELD_SEQ_BT:
        if (layout->mjpeg) break;
        layout->sequential = true;
        layout->bottom_field_first = field == V4L2_FIELD_SEQ_BT;
        return;
      case V4L2_FIELD_ALTERNATE:
        if (layout->mjpeg) break;
        layout->alternate = true;
        return;
      case V4L2_FIELD_ANY:
      case V4L2_FIELD_NONE:
        return;
      case V4L2_FIELD_INTERLACED_TB:
        layout->woven = true;
        return;
      case V4L2_FIELD_INTERLACED_BT:
        layout->woven = true;
        layout->bottom_field_first = true;
        return;
      case V4L2_FIELD_INTERLACED: {
        layout->woven = true;
        v4l2_std_id standard = 0;
        layout->bottom_field_first =
            RetryIoctl(fd_, VIDIOC_G_STD, &standard) == 0 && (standard & V4L2_STD_525_60) != 0 &&
            (standard & V4L2_STD_625_50) == 0;
        return;
      }
      default:
        break;
    }
    report_.AddMessage("'" + name_ + "': the camera gives its fields apart (V4L2 field order " +
                       std::to_string(field) + "), not woven frames: read as they come");
  }

  void MapBuffers() {
    v4l2_requestbuffers request{};
    request.count = kBufferCount;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    if (RetryIoctl(fd_, VIDIOC_REQBUFS, &request) < 0 || request.count < 2) {
      Fail("cannot get streaming buffers");
    }
    for (uint32_t i = 0; i < request.count; ++i) {
      v4l2_buffer buffer{};
      buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buffer.memory = V4L2_MEMORY_MMAP;
      buffer.index = i;
      if (RetryIoctl(fd_, VIDIOC_QUERYBUF, &buffer) < 0) Fail("cannot query a buffer");
      void* start = mmap(nullptr, buffer.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_,
                         buffer.m.offset);
      if (start == MAP_FAILED) Fail("cannot map a buffer");
      buffers_.push_back({start, buffer.length});
      Requeue(&buffer);
    }
  }

  void StartStreaming() {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (RetryIoctl(fd_, VIDIOC_STREAMON, &type) < 0) Fail("cannot start streaming");
    streaming_ = true;
  }

  void Requeue(v4l2_buffer* buffer) {
    if (RetryIoctl(fd_, VIDIOC_QBUF, buffer) < 0) Fail("cannot queue a buffer");
  }

  void CountSequenceGap(uint32_t sequence) {
    if (have_sequence_ && sequence > last_sequence_ + 1) {
      report_.frames_dropped += static_cast<long>(sequence - last_sequence_ - 1);
    }
    if (!have_sequence_) first_sequence_ = sequence;
    have_sequence_ = true;
    last_sequence_ = sequence;
  }

  void Release() {
    if (streaming_) {
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      RetryIoctl(fd_, VIDIOC_STREAMOFF, &type);
      streaming_ = false;
    }
    for (const Mapping& mapping : buffers_) munmap(mapping.start, mapping.length);
    buffers_.clear();
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
  }

  struct Mapping {
    void* start;
    size_t length;
  };

  std::string device_;
  std::string name_;
  PixelFormat format_;
  int fd_ = -1;
  double fps_ = 0.0;
  bool streaming_ = false;
  std::vector<Mapping> buffers_;
  std::unique_ptr<CaptureFrames> frames_;
  bool alternate_ = false;  // each field in a buffer of its own (CaptureLayout::alternate)
  std::deque<VideoFrame> ready_;  // converted, not yet handed out
  bool have_sequence_ = false;
  uint32_t first_sequence_ = 0;
  uint32_t last_sequence_ = 0;
  double first_time_ms_ = -1.0;
  FrameSourceReport report_;
};

}  // namespace

std::unique_ptr<FrameSource> OpenV4l2Source(const std::string& device,
                                            const FrameSourceOptions& options) {
  if (device.empty()) throw std::invalid_argument("v4l2: no device given (v4l2:/dev/video0)");
  return std::make_unique<V4l2Source>(device, options);
}

}  // namespace dvm::media
