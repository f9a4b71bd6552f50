#include "media/video_reader.h"

#include <algorithm>
#include <condition_variable>
#include <cmath>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "media/av_error.h"
#include "media/av_handles.h"
#include "media/av_time.h"
#include "media/deinterlacer.h"
#include "media/frame_converter.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/avutil.h>
#include <libavutil/display.h>
#include <libavutil/log.h>
#include <libavutil/pixdesc.h>
}

namespace dvm::media {
namespace {

// How a player shows the stream's stored frames, from its display matrix: a quarter turn
// for a phone's portrait recording (landscape frames), a mirror for some front cameras.
// One of the eight axis-aligned orientations, as where a stored pixel (x, y) of a w×h
// frame is shown: with `swap` at (flip_x ? h−1−y : y, flip_y ? w−1−x : x), else at
// (flip_x ? w−1−x : x, flip_y ? h−1−y : y). So a clockwise quarter turn is {swap, flip_x},
// a half turn {flip_x, flip_y}, a mirror {flip_x}.
struct Orientation {
  bool swap = false, flip_x = false, flip_y = false;
  bool upright() const { return !swap && !flip_x && !flip_y; }
};

// The orientation ffmpeg's autorotation shows the frames in: the display matrix's 2×2 part
// [m0 m1; m3 m4], scaled to unit columns, read as the nearest of the eight (checked against
// ffmpeg 5.1 for every turn and mirror). A matrix that is not within 1° of one of them is
// left out, and said so in `note`.
Orientation DisplayOrientation(const AVStream* stream, std::string* note) {
  size_t size = 0;
  const uint8_t* data = av_stream_get_side_data(stream, AV_PKT_DATA_DISPLAYMATRIX, &size);
  if (data == nullptr || size < 9 * sizeof(int32_t)) return {};
  int32_t matrix[9];
  std::memcpy(matrix, data, sizeof(matrix));
  const double a = matrix[0] / 65536.0, b = matrix[1] / 65536.0, c = matrix[3] / 65536.0, d = matrix[4] / 65536.0;
  const double first = std::hypot(a, c), second = std::hypot(b, d);
  if (!(first > 0.0 && second > 0.0)) return {};
  const double tolerance = std::sin(M_PI / 180.0);
  if (std::abs(b) / second < tolerance && std::abs(c) / first < tolerance) return {false, a < 0.0, d < 0.0};
  if (std::abs(a) / first < tolerance && std::abs(d) / second < tolerance) return {true, c < 0.0, b < 0.0};
  double turn = -av_display_rotation_get(matrix);  // counter-clockwise → clockwise
  turn -= 360.0 * std::floor(turn / 360.0);
  *note = "its display matrix turns frames by " + std::to_string(std::lround(turn)) +
          "°, not a multiple of 90°: frames are read as stored";
  return {};
}

// Shows one plane of `w`×`h` pixels of kBytes each as `o` says, from `src` into `dst`
// (rows `src_stride` and `dst_stride` bytes apart). With `swap` in tiles of 64×64 pixels,
// so that both planes' rows stay in cache (4K, one byte a pixel: 3.0 ms against 5.4 ms row
// by row; three bytes: 8.5 against 13.7).
template <int kBytes>
void OrientPlane(Orientation o, int w, int h, const uint8_t* src, int src_stride, uint8_t* dst, int dst_stride) {
  auto copy = [](const uint8_t* from, uint8_t* to) {
    for (int k = 0; k < kBytes; ++k) to[k] = from[k];
  };
  if (!o.swap) {
    for (int y = 0; y < h; ++y) {
      const uint8_t* row = src + static_cast<size_t>(y) * src_stride;
      uint8_t* out = dst + static_cast<size_t>(o.flip_y ? h - 1 - y : y) * dst_stride;
      for (int x = 0; x < w; ++x) {
        copy(row + static_cast<size_t>(x) * kBytes, out + static_cast<size_t>(o.flip_x ? w - 1 - x : x) * kBytes);
      }
    }
    return;
  }
  constexpr int kTile = 64;
  for (int y0 = 0; y0 < h; y0 += kTile) {
    for (int x0 = 0; x0 < w; x0 += kTile) {
      const int y1 = std::min(h, y0 + kTile), x1 = std::min(w, x0 + kTile);
      for (int x = x0; x < x1; ++x) {
        // Stored (x, y) is shown at column (flip_x ? h − 1 − y : y), row (flip_y ? w − 1 − x : x).
        uint8_t* out = dst + static_cast<size_t>(o.flip_y ? w - 1 - x : x) * dst_stride;
        for (int y = y0; y < y1; ++y) {
          copy(src + static_cast<size_t>(y) * src_stride + static_cast<size_t>(x) * kBytes,
               out + static_cast<size_t>(o.flip_x ? h - 1 - y : y) * kBytes);
        }
      }
    }
  }
}

// Shows a packed frame as `o` says (through `scratch`): for the formats whose planes
// OrientPlanes cannot take.
void Orient(Orientation o, VideoFrame* frame, std::vector<uint8_t>* scratch) {
  const int w = frame->width, h = frame->height, n = ChannelCount(frame->format);
  const int out_w = o.swap ? h : w;
  scratch->resize(frame->pixels.size());
  if (n == 3) {
    OrientPlane<3>(o, w, h, frame->pixels.data(), w * 3, scratch->data(), out_w * 3);
  } else {
    OrientPlane<1>(o, w, h, frame->pixels.data(), w, scratch->data(), out_w);
  }
  frame->pixels.swap(*scratch);
  if (o.swap) std::swap(frame->width, frame->height);
}

// Shows a decoded frame as `o` says, plane by plane, into `shown` (a buffer of the shown
// size, the same pixel format and properties), for 8-bit planar YUV: half the bytes of
// the BGR picture. A swap needs chroma subsampled alike both ways (4:2:0, 4:4:4; 4:2:2
// would turn into 4:4:0). False for any other format: the BGR picture is oriented instead.
bool OrientPlanes(Orientation o, const AVFrame* frame, AVFrame* shown) {
  const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(static_cast<AVPixelFormat>(frame->format));
  if (desc == nullptr || (desc->flags & AV_PIX_FMT_FLAG_PLANAR) == 0 ||
      (desc->flags & AV_PIX_FMT_FLAG_RGB) != 0 || desc->nb_components != 3 || desc->comp[0].depth != 8 ||
      (o.swap && desc->log2_chroma_w != desc->log2_chroma_h)) {
    return false;
  }
  const int shown_width = o.swap ? frame->height : frame->width;
  const int shown_height = o.swap ? frame->width : frame->height;
  // The buffer is kept from frame to frame (a new one each frame cost page faults).
  if (shown->buf[0] == nullptr || shown->format != frame->format ||
      shown->width != shown_width || shown->height != shown_height) {
    av_frame_unref(shown);
    shown->format = frame->format;
    shown->width = shown_width;
    shown->height = shown_height;
    if (av_frame_get_buffer(shown, 0) < 0) return false;
  } else if (av_frame_make_writable(shown) < 0) {
    return false;
  }
  // What the conversion reads besides the pixels.
  shown->color_range = frame->color_range;
  shown->colorspace = frame->colorspace;
  for (int plane = 0; plane < 3; ++plane) {
    const int w = AV_CEIL_RSHIFT(frame->width, plane == 0 ? 0 : desc->log2_chroma_w);
    const int h = AV_CEIL_RSHIFT(frame->height, plane == 0 ? 0 : desc->log2_chroma_h);
    OrientPlane<1>(o, w, h, frame->data[plane], frame->linesize[plane], shown->data[plane], shown->linesize[plane]);
  }
  return true;
}

// A file, "-" (stdin) or a FIFO, decoded by libavformat/libavcodec.
class DecodedSource final : public FrameSource {
 public:
  DecodedSource(const std::string& input, const FrameSourceOptions& options)
      : name_(input == "-" ? "stdin" : input), format_(options.format), deinterlace_(options.deinterlace) {
    const std::string url = input == "-" ? "pipe:0" : input;
    AVFormatContext* raw_format = nullptr;
    ThrowIfAvError(avformat_open_input(&raw_format, url.c_str(), nullptr, nullptr),
                   "cannot open video '" + name_ + "'");
    format_context_.reset(raw_format);
    ThrowIfAvError(avformat_find_stream_info(format_context_.get(), nullptr),
                   "cannot read the streams of '" + name_ + "'");
    const AVCodec* codec = nullptr;
    stream_index_ =
        av_find_best_stream(format_context_.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
    if (stream_index_ == AVERROR_STREAM_NOT_FOUND) {
      throw std::invalid_argument("'" + name_ + "' is not a video: it has no video stream");
    }
    if (stream_index_ < 0 || codec == nullptr) {
      throw std::invalid_argument("'" + name_ + "': no decoder for its video stream");
    }
    AVStream* stream = format_context_->streams[stream_index_];
    codec_context_.reset(avcodec_alloc_context3(codec));
    if (!codec_context_) throw std::runtime_error("out of memory opening '" + name_ + "'");
    ThrowIfAvError(avcodec_parameters_to_context(codec_context_.get(), stream->codecpar),
                   "cannot set up the decoder for '" + name_ + "'");
    codec_context_->thread_count = options.single_threaded_decode ? 1 : 0;
    codec_context_->pkt_timebase = stream->time_base;
    ThrowIfAvError(avcodec_open2(codec_context_.get(), codec, nullptr),
                   "cannot open the " + std::string(codec->name) + " decoder for '" + name_ +
                       "'");
    const AVRational rate = stream->avg_frame_rate.num > 0 ? stream->avg_frame_rate
                                                           : stream->r_frame_rate;
    fps_ = rate.num > 0 && rate.den > 0 ? av_q2d(rate) : 0.0;
    // A stream that says it is interlaced gives two pictures a frame with kFields (one that
    // does not, from its first interlaced frame: see ReceiveFrame).
    const AVFieldOrder fields = stream->codecpar->field_order;
    gives_fields_ = deinterlace_ == Deinterlace::kFields && fields != AV_FIELD_UNKNOWN &&
                    fields != AV_FIELD_PROGRESSIVE;
    if (stream->start_time != AV_NOPTS_VALUE) {
      start_pts_ = stream->start_time;
      have_start_ = true;
    }
    std::string turn_note;
    orientation_ = DisplayOrientation(stream, &turn_note);
    if (!turn_note.empty()) report_.AddMessage("'" + name_ + "': " + turn_note);
    packet_.reset(av_packet_alloc());
    frame_.reset(av_frame_alloc());
    shown_.reset(av_frame_alloc());
    deinterlaced_.reset(av_frame_alloc());
    if (!packet_ || !frame_ || !shown_ || !deinterlaced_) {
      throw std::runtime_error("out of memory opening '" + name_ + "'");
    }
  }

  bool Next(VideoFrame* out) override {
    while (true) {
      if (ReceiveDeinterlaced(out)) return true;
      if (ReceiveFrame(out)) return true;
      if (flushed_) {
        if (deinterlacer_ == nullptr) return false;
        deinterlacer_->Flush();  // gives out the frame bwdif held back
        return ReceiveDeinterlaced(out);
      }
      FeedPacket();
    }
  }

  const FrameSourceReport& report() const override { return report_; }
  double nominal_fps() const override { return gives_fields_ ? 2.0 * fps_ : fps_; }
  double stream_start_ms() const override {
    return have_start_ ? TimestampToMs(start_pts_, stream()->time_base) : 0.0;
  }
  const std::string& name() const override { return name_; }
  bool live() const override { return false; }

 private:
  // Sends the next packet of our stream to the decoder (or the flush at the end).
  void FeedPacket() {
    while (true) {
      const int status = av_read_frame(format_context_.get(), packet_.get());
      if (status == AVERROR_INVALIDDATA && packets_sent_ == 0) {
        throw std::runtime_error(UnreadableStart());
      }
      if (status == AVERROR_EOF || status == AVERROR_INVALIDDATA) {
        // A truncated or garbled tail ends the stream; what was decoded stands.
        if (status != AVERROR_EOF) {
          ++report_.frames_damaged;
          report_.AddMessage("'" + name_ + "': unreadable data after frame " +
                                   std::to_string(next_index_) + ": stopped there");
        }
        avcodec_send_packet(codec_context_.get(), nullptr);
        flushed_ = true;
        return;
      }
      ThrowIfAvError(status, "cannot read '" + name_ + "'");
      if (packet_->stream_index != stream_index_) {
        av_packet_unref(packet_.get());
        continue;
      }
      const int sent = avcodec_send_packet(codec_context_.get(), packet_.get());
      const int64_t pts = packet_->pts;
      av_packet_unref(packet_.get());
      if (sent >= 0) ++packets_sent_;
      if (sent < 0 && sent != AVERROR(EAGAIN)) {
        ++report_.frames_damaged;
        report_.AddMessage("'" + name_ + "': damaged packet" +
                                 (pts == AV_NOPTS_VALUE ? std::string()
                                                        : " at " + FormatMs(PtsToMs(pts))) +
                                 " skipped (" + AvErrorText(sent) + ")");
      }
      return;
    }
  }

  bool ReceiveFrame(VideoFrame* out) {
    while (true) {
      const int status = avcodec_receive_frame(codec_context_.get(), frame_.get());
      if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return false;
      if (status < 0) {
        ++report_.frames_damaged;
        report_.AddMessage("'" + name_ + "': frame " + std::to_string(next_index_) +
                                 " could not be decoded (" + AvErrorText(status) + ")");
        continue;
      }
      const long index = next_index_++;
      double pts_ms = last_pts_ms_ + FrameMs();
      const int64_t pts = frame_->best_effort_timestamp;
      if (pts != AV_NOPTS_VALUE) {
        if (!have_start_) {
          start_pts_ = pts;
          have_start_ = true;
        }
        pts_ms = PtsToMs(pts);
      } else if (index == 0) {
        pts_ms = stream_start_ms();
      }
      last_pts_ms_ = pts_ms;
      const bool corrupt = frame_->decode_error_flags != 0 ||
                           (frame_->flags & AV_FRAME_FLAG_CORRUPT) != 0;
      if (corrupt) {
        ++report_.frames_damaged;
        report_.AddMessage("'" + name_ + "': frame " + std::to_string(index) + " at " +
                                 FormatMs(pts_ms) + " is damaged: skipped");
        av_frame_unref(frame_.get());
        continue;
      }
      if (frame_->interlaced_frame != 0 && !said_interlaced_) {
        said_interlaced_ = true;
        if (deinterlace_ == Deinterlace::kOff) {
          report_.AddMessage("'" + name_ + "': " + InterlacedNote());
        } else {
          deinterlacer_ = Deinterlacer::For(deinterlace_);
          gives_fields_ = deinterlace_ == Deinterlace::kFields;
        }
      }
      if (deinterlacer_ != nullptr) {
        // From the first interlaced frame on, every frame goes through bwdif (which passes
        // progressive ones as they are), in order; a frame comes out one frame later.
        frame_->pts = pts != AV_NOPTS_VALUE ? pts : std::llround(pts_ms / 1000.0 / av_q2d(stream()->time_base));
        const bool first = !deinterlacer_->sent_any();
        try {
          deinterlacer_->Send(frame_.get(), stream()->time_base, index, pts_ms);
        } catch (const std::runtime_error& e) {
          if (!first) throw std::runtime_error("'" + name_ + "': " + e.what());
          // bwdif cannot take these frames at all (too few rows): as they are, then.
          report_.AddMessage("'" + name_ + "': frames are interlaced, but " + e.what() +
                                   ": they are read as they are");
          deinterlacer_.reset();
          deinterlace_ = Deinterlace::kOff;
          gives_fields_ = false;
          Deliver(frame_.get(), index, pts_ms, out);
          av_frame_unref(frame_.get());
          return true;
        }
        av_frame_unref(frame_.get());
        if (first) report_.AddMessage("'" + name_ + "': " + InterlacedNote());
        if (ReceiveDeinterlaced(out)) return true;
        continue;
      }
      Deliver(frame_.get(), index, pts_ms, out);
      av_frame_unref(frame_.get());
      return true;
    }
  }

  // The next frame bwdif gives out, numbered and timed after the decoded frame it came
  // from (see Deinterlacer::Receive; a second field's time is half a nominal frame on where
  // the next frame is not just after it: the last frame, joined recordings).
  bool ReceiveDeinterlaced(VideoFrame* out) {
    long index = 0;
    double pts_ms = 0.0;
    if (deinterlacer_ == nullptr ||
        !deinterlacer_->Receive(deinterlaced_.get(), &index, &pts_ms, FrameMs(), 3.0 * FrameMs())) {
      return false;
    }
    Deliver(deinterlaced_.get(), index, pts_ms, out);
    av_frame_unref(deinterlaced_.get());
    return true;
  }

  // Converts a decoded (or deinterlaced) picture into `out`: square pixels, upright.
  void Deliver(const AVFrame* picture, long index, double pts_ms, VideoFrame* out) {
    const AVRational sar = av_guess_sample_aspect_ratio(format_context_.get(), stream(), const_cast<AVFrame*>(picture));
    int width = 0, height = 0;
    SquarePixelSize(picture->width, picture->height, sar.num, sar.den, &width, &height);
    if ((width != picture->width || height != picture->height) && !said_resampled_) {
      said_resampled_ = true;
      report_.AddMessage("'" + name_ + "': its pixels are " + std::to_string(sar.num) + ":" +
                               std::to_string(sar.den) + ", not square: frames are resampled from " +
                               std::to_string(picture->width) + "×" + std::to_string(picture->height) +
                               " to " + std::to_string(width) + "×" + std::to_string(height) +
                               ", as shown");
    }
    // Oriented before converting where the planes allow it (see OrientPlanes), else after.
    if (!orientation_.upright() && OrientPlanes(orientation_, picture, shown_.get())) {
      if (orientation_.swap) std::swap(width, height);
      converter_.Convert(shown_.get(), format_, out, width, height);
    } else {
      converter_.Convert(picture, format_, out, width, height);
      if (!orientation_.upright()) Orient(orientation_, out, &orient_scratch_);
    }
    out->frame_index = index;
    out->pts_ms = pts_ms;
    ++report_.frames_delivered;
  }

  std::string InterlacedNote() const {
    return std::string("frames are interlaced: ") + DeinterlaceNote(deinterlace_);
  }

  // Why not even the first packet of a stream whose header could be read. An MP4 or
  // MOV written with its index (the moov box) after the data, as most cameras and encoders
  // write it, has to be read by seeking back: through a pipe it cannot be (ffmpeg fails the
  // same way).
  std::string UnreadableStart() const {
    const AVIOContext* io = format_context_->pb;
    const bool seekable = io != nullptr && (io->seekable & AVIO_SEEKABLE_NORMAL) != 0;
    const AVInputFormat* input = format_context_->iformat;
    const std::string demuxer = input != nullptr ? input->name : "";
    if (!seekable && demuxer.rfind("mov", 0) == 0) {
      return "'" + name_ + "': an MP4 or MOV file whose index (moov box) follows its data cannot be read " +
             "through a pipe: give the file's path instead, or rewrite it with its index first " +
             "(ffmpeg -i IN -c copy -movflags +faststart OUT.mp4)";
    }
    return "'" + name_ + "': unreadable data before its first video frame";
  }

  AVStream* stream() const { return format_context_->streams[stream_index_]; }
  // A stored frame's nominal duration (40 ms when the stream gives no rate).
  double FrameMs() const { return fps_ > 0.0 ? 1000.0 / fps_ : 40.0; }
  double PtsToMs(int64_t pts) const { return TimestampToMs(pts, stream()->time_base); }
  static std::string FormatMs(double ms) {
    return std::to_string(static_cast<long>(std::lround(ms))) + " ms";
  }

  std::string name_;
  PixelFormat format_;
  InputFormatPtr format_context_;
  CodecContextPtr codec_context_;
  PacketPtr packet_;
  FramePtr frame_;
  FrameConverter converter_;
  Orientation orientation_;  // see DisplayOrientation
  bool said_resampled_ = false;  // the report says once that pixels are not square
  bool said_interlaced_ = false;  // … and that frames are interlaced
  FramePtr shown_;  // the decoded frame oriented (OrientPlanes)
  Deinterlace deinterlace_;
  std::unique_ptr<Deinterlacer> deinterlacer_;  // from the first interlaced frame on
  FramePtr deinterlaced_;
  std::vector<uint8_t> orient_scratch_;  // the converted picture oriented (Orient)
  int stream_index_ = -1;
  double fps_ = 0.0;  // of the stored frames (nominal_fps() counts fields when it gives them)
  bool gives_fields_ = false;  // one picture per field (Deinterlace::kFields, interlaced)
  int64_t start_pts_ = 0;
  bool have_start_ = false;
  bool flushed_ = false;
  long next_index_ = 0;
  long packets_sent_ = 0;  // of our stream, accepted by the decoder
  double last_pts_ms_ = 0.0;
  FrameSourceReport report_;
};

// Decodes on its own thread into a short queue; the oldest frame goes when it is full.
class LiveSource final : public FrameSource {
 public:
  LiveSource(std::unique_ptr<FrameSource> inner, int queue_frames)
      : inner_(std::move(inner)), capacity_(static_cast<size_t>(queue_frames)),
        name_(inner_->name()), fps_(inner_->nominal_fps()),
        start_ms_(inner_->stream_start_ms()) {
    worker_ = std::thread([this] { Produce(); });
  }

  ~LiveSource() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    worker_.join();
  }

  bool Next(VideoFrame* frame) override {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !queue_.empty() || done_; });
    if (queue_.empty()) {
      report_ = inner_report_;
      report_.frames_delivered = delivered_;
      report_.frames_dropped += dropped_;
      if (error_) std::rethrow_exception(error_);
      return false;
    }
    std::swap(*frame, queue_.front());
    spare_ = std::move(queue_.front());
    queue_.pop_front();
    ++delivered_;
    report_ = inner_report_;
    report_.frames_delivered = delivered_;
    report_.frames_dropped += dropped_;
    return true;
  }

  const FrameSourceReport& report() const override { return report_; }
  double nominal_fps() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return fps_;  // the inner source's as of its last frame (fields: see Deinterlace)
  }
  double stream_start_ms() const override { return start_ms_; }
  const std::string& name() const override { return name_; }
  bool live() const override { return true; }

 private:
  void Produce() {
    try {
      while (true) {
        VideoFrame frame;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (stop_) break;
          frame = std::move(spare_);
        }
        if (!inner_->Next(&frame)) break;
        std::lock_guard<std::mutex> lock(mutex_);
        if (queue_.size() >= capacity_) {
          queue_.pop_front();
          ++dropped_;
        }
        queue_.push_back(std::move(frame));
        inner_report_ = inner_->report();
        fps_ = inner_->nominal_fps();
        changed_.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    inner_report_ = inner_->report();
    done_ = true;
    changed_.notify_all();
  }

  std::unique_ptr<FrameSource> inner_;
  size_t capacity_;
  std::string name_;
  double fps_;
  double start_ms_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<VideoFrame> queue_;
  VideoFrame spare_;
  bool stop_ = false;
  bool done_ = false;
  long dropped_ = 0;
  long delivered_ = 0;
  std::exception_ptr error_;
  FrameSourceReport inner_report_;
  FrameSourceReport report_;
  std::thread worker_;
};

}  // namespace

void SilenceLibavLog() { av_log_set_level(AV_LOG_QUIET); }

int ChannelCount(PixelFormat format) { return format == PixelFormat::kBgr24 ? 3 : 1; }

bool FrameSourceOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (live_queue_frames < 1) return fail("live_queue_frames must be at least 1");
  if (capture_width < 16 || capture_height < 16 || capture_width > 8192 ||
      capture_height > 8192) {
    return fail("capture size must be between 16 and 8192 pixels a side");
  }
  if (!(capture_fps > 0.0 && capture_fps <= 1000.0)) {
    return fail("capture fps must be in (0, 1000]");
  }
  return true;
}

std::unique_ptr<FrameSource> OpenDecodedSource(const std::string& path_or_dash,
                                               const FrameSourceOptions& options) {
  return std::make_unique<DecodedSource>(path_or_dash, options);
}

std::unique_ptr<FrameSource> MakeLiveSource(std::unique_ptr<FrameSource> inner,
                                            int queue_frames) {
  if (!inner) throw std::invalid_argument("MakeLiveSource: no source");
  if (queue_frames < 1) throw std::invalid_argument("MakeLiveSource: queue must hold a frame");
  return std::make_unique<LiveSource>(std::move(inner), queue_frames);
}

std::unique_ptr<FrameSource> OpenFrameSource(const std::string& input,
                                             const FrameSourceOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("frame source options: " + why);
  if (input.empty()) throw std::invalid_argument("no video input given");
  const std::string v4l2_prefix = "v4l2:";
  if (input.compare(0, v4l2_prefix.size(), v4l2_prefix) == 0) {
    return OpenV4l2Source(input.substr(v4l2_prefix.size()), options);
  }
  auto source = OpenDecodedSource(input, options);
  if (options.live) return MakeLiveSource(std::move(source), options.live_queue_frames);
  return source;
}

}  // namespace dvm::media
