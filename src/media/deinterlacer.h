#pragma once
// Internal to dvm_media: deinterlaces decoded frames with libavfilter's bwdif (the
// motion-adaptive deinterlacer `ffmpeg -vf bwdif` runs), for the video reader.
//
// Only frames flagged interlaced are deinterlaced; progressive ones pass through as they
// are (bwdif's deint=interlaced), so a stream that mixes both keeps its progressive frames
// whole. One frame comes out per frame (at the first field's time), or one per field (at
// each field's time: twice the frame rate, twice the time resolution of a moving mouth;
// a progressive frame still gives one). bwdif looks one frame ahead, so a frame comes out
// after the next one went in, and the last after Flush().
//
//   Deinterlacer deinterlacer(Deinterlacer::Rate::kFrames);
//   deinterlacer.Send(decoded, stream_time_base);   // throws if bwdif cannot take it
//   while (deinterlacer.Receive(out)) { … out->opaque is the decoded frame's … }
//   deinterlacer.Flush();                           // at the end, then Receive the rest

#include <deque>

#include "media/av_handles.h"

extern "C" {
#include <libavutil/rational.h>
}

namespace dvm::media {

class Deinterlacer {
 public:
  enum class Rate { kFrames, kFields };

  explicit Deinterlacer(Rate rate) : rate_(rate) {}

  // Sends a decoded frame (its pts in `time_base`, which must not change); the frame is
  // referenced, not taken. A frame of another size or pixel format than the last first
  // drains what the filter holds, then starts a new one. Throws std::runtime_error when
  // libavfilter cannot set bwdif up for the frame (e.g. fewer than 4 rows).
  void Send(const AVFrame* frame, AVRational time_base);
  // Sends the end of the stream: the filter gives out the frames it held back.
  void Flush();
  // The next deinterlaced frame into `out` (unreferenced first); false when none is ready.
  // It keeps the properties of the frame it came from, `opaque` among them; its pts is in
  // bwdif's time base (half the input's), which the reader does not use.
  bool Receive(AVFrame* out);

 private:
  void Build(const AVFrame* frame, AVRational time_base);
  void Drain();  // ends the current graph, keeping what it gives out in `ready_`
  void Free();

  Rate rate_;
  FilterGraphPtr graph_;
  AVFilterContext* source_ = nullptr;  // filters of graph_, freed with it
  AVFilterContext* sink_ = nullptr;
  int width_ = 0, height_ = 0, format_ = -1;
  std::deque<FramePtr> ready_;  // given out by a graph that was replaced
};

}  // namespace dvm::media
