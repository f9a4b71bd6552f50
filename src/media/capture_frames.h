#pragma once
// Internal to dvm_media: turns V4L2 capture buffers (YUYV or MJPEG) into VideoFrames, for
// the V4L2 source, so that what it does with the bytes can be tested without a camera.
//
// The source asks the driver for progressive frames (V4L2_FIELD_NONE), but a driver may
// answer with woven ones (V4L2_FIELD_INTERLACED*: analogue capture cards, whose PAL and
// NTSC signals are interlaced), with both fields one after the other in a buffer
// (V4L2_FIELD_SEQ_TB/BT, the older first), or with each field in a buffer of its own
// (V4L2_FIELD_ALTERNATE: AddField), the last two YUYV only and woven first. Those are
// deinterlaced by bwdif as the video reader deinterlaces interlaced files (see
// Deinterlace): one frame per frame, one per field at twice the rate (a frame's second
// field half a frame after its first), or as they come.
// bwdif looks one frame ahead, so a deinterlaced buffer comes out when the next one goes in:
// one frame (40 ms at 25 frames/s) of delay for a live source.
//
//   CaptureFrames frames("v4l2:/dev/video0", layout, PixelFormat::kBgr24,
//                        Deinterlace::kFrames, 25.0, &report);
//   std::deque<VideoFrame> ready;
//   frames.Add(buffer_bytes, bytes_used, sequence, time_ms, &ready);   // per buffer
//   frames.AddField(buffer_bytes, bottom, sequence, time_ms, &ready);  // alternate

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "media/av_handles.h"
#include "media/deinterlacer.h"
#include "media/frame_converter.h"
#include "media/video_reader.h"

namespace dvm::media {

// How the driver lays a captured picture out in a buffer.
struct CaptureLayout {
  bool mjpeg = false;  // else YUYV (4:2:2, packed)
  int width = 0;
  int height = 0;
  int bytes_per_line = 0;  // YUYV rows
  bool woven = false;      // both fields of an interlaced frame, line by line
  bool sequential = false;  // both fields, the first in time all above the other (YUYV)
  bool alternate = false;   // one field a buffer, of the frame's height (YUYV: AddField)
  bool bottom_field_first = false;  // woven and sequential buffers
};

class CaptureFrames {
 public:
  // `nominal_fps` times a second field when the buffers' own times cannot (the first and
  // the last); `report` (kept) receives damaged buffers and the interlacing note.
  CaptureFrames(std::string name, const CaptureLayout& layout, PixelFormat format,
                Deinterlace deinterlace, double nominal_fps, FrameSourceReport* report);
  ~CaptureFrames();
  CaptureFrames(const CaptureFrames&) = delete;
  CaptureFrames& operator=(const CaptureFrames&) = delete;

  // Converts one buffer (`index` its number, `time_ms` its time) and appends the frames
  // that come of it to `out`: none for an MJPEG buffer that does not decode (reported), or
  // while bwdif holds it back.
  void Add(const std::uint8_t* bytes, std::size_t bytes_used, long index, double time_ms,
           std::deque<VideoFrame>* out);
  // With CaptureLayout::alternate, one field (the bottom one or the top), woven with the
  // next one into a frame when that is of the other parity and has the same `index` (V4L2
  // numbers both fields of a frame alike); `time_ms` the field's own time. A field whose
  // partner did not come (fields drop one at a time) is left out, and said so once.
  void AddField(const std::uint8_t* bytes, bool bottom, long index, double time_ms,
                std::deque<VideoFrame>* out);
  // One frame per field (Deinterlace::kFields of interlaced buffers): twice the frame rate.
  bool gives_fields() const { return deinterlacer_ != nullptr && deinterlace_ == Deinterlace::kFields; }

 private:
  AVFrame* View(std::uint8_t* yuyv);  // view_, borrowing YUYV rows (bytes_per_line apart)
  std::uint8_t* Weave(const std::uint8_t* bytes);  // a sequential buffer into rewoven_
  void CopyField(const std::uint8_t* bytes, bool bottom);  // a field's rows into rewoven_
  void Send(AVFrame* picture, bool bottom_first, long index, double time_ms, std::deque<VideoFrame>* out);
  void SendToDeinterlacer(AVFrame* picture, bool bottom_first, long index, double time_ms,
                          std::deque<VideoFrame>* out);
  void Deliver(const AVFrame* picture, long index, double time_ms, std::deque<VideoFrame>* out);

  std::string name_;
  CaptureLayout layout_;
  PixelFormat format_;
  Deinterlace deinterlace_;
  double nominal_fps_;
  FrameSourceReport* report_;
  CodecContextPtr decoder_;  // MJPEG only
  FramePtr decoded_;
  PacketPtr packet_;
  FramePtr view_;  // YUYV: a borrowed view of the buffer (or of rewoven_)
  std::vector<std::uint8_t> rewoven_;  // a sequential buffer's fields, or two alternate ones, woven
  struct PendingField {  // an alternate field waiting for the other
    bool bottom;
    long index;
    double time_ms;
  };
  std::optional<PendingField> pending_;
  bool told_unpaired_ = false;
  std::unique_ptr<Deinterlacer> deinterlacer_;  // woven buffers, unless Deinterlace::kOff
  FramePtr deinterlaced_;
  FrameConverter converter_;
};

}  // namespace dvm::media
