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
// Each output is numbered and timed after the frame it came from (matched through
// AVFrame::opaque, not by time: joined MPEG-TS recordings restart their timestamps, and
// bwdif's second field's time is then wrong).
//
//   Deinterlacer deinterlacer(Deinterlacer::Rate::kFrames);
//   deinterlacer.Send(decoded, stream_time_base, index, time_ms);  // throws if bwdif cannot take it
//   while (deinterlacer.Receive(out, &index, &time_ms, frame_ms, max_step_ms)) { … }
//   deinterlacer.Flush();                           // at the end, then Receive the rest

#include <deque>
#include <memory>

#include "media/av_handles.h"
#include "media/video_reader.h"

extern "C" {
#include <libavutil/rational.h>
}

namespace dvm::media {

class Deinterlacer {
 public:
  enum class Rate { kFrames, kFields };

  explicit Deinterlacer(Rate rate) : rate_(rate) {}
  // The deinterlacer `mode` asks for: none for Deinterlace::kOff.
  static std::unique_ptr<Deinterlacer> For(Deinterlace mode);

  // Sends a decoded frame numbered `index`, shown at `time_ms` (its pts in `time_base`,
  // which must not change); the frame is referenced, not taken (its `opaque` is set to
  // name it). A frame of another size or pixel format than the last first drains what the
  // filter holds, then starts a new one. Throws std::runtime_error when libavfilter cannot
  // set bwdif up for the frame (e.g. fewer than 4 rows); nothing is sent then.
  void Send(AVFrame* frame, AVRational time_base, long index, double time_ms);
  // Sends the end of the stream: the filter gives out the frames it held back.
  void Flush();
  // The next deinterlaced frame into `out` (unreferenced first); false when none is ready.
  // *index and *time_ms are those of the frame it came from; with Rate::kFields a frame's
  // first field is numbered 2·index, its second 2·index + 1, half way to the next frame
  // sent, or half of `frame_ms` later where that one is not yet sent or not within
  // `max_step_ms` (dropped or joined frames). A progressive frame gives one. `out` keeps the
  // properties of the frame it came from; its pts is in bwdif's time base (half the
  // input's), for nobody to use.
  bool Receive(AVFrame* out, long* index, double* time_ms, double frame_ms, double max_step_ms);
  // Whether any frame was sent yet.
  bool sent_any() const { return sent_any_; }

 private:
  void Build(const AVFrame* frame, AVRational time_base);
  void Drain();  // ends the current graph, keeping what it gives out in `ready_`
  void Free();

  struct SentFrame {
    long index;
    double time_ms;
    int given = 0;  // frames bwdif gave out for it so far (two for kFields' fields)
  };

  Rate rate_;
  std::deque<SentFrame> sent_;  // not yet all given out
  bool sent_any_ = false;
  FilterGraphPtr graph_;
  AVFilterContext* source_ = nullptr;  // filters of graph_, freed with it
  AVFilterContext* sink_ = nullptr;
  int width_ = 0, height_ = 0, format_ = -1;
  std::deque<FramePtr> ready_;  // given out by a graph that was replaced
};

// What is done with interlaced frames in `mode`, as the reports say it after saying that
// frames are interlaced: "deinterlaced (bwdif), one frame per frame, at its first field's
// time", "… one frame per field, at twice the frame rate" or "read as they are (…)".
const char* DeinterlaceNote(Deinterlace mode);

}  // namespace dvm::media
