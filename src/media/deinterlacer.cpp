#include "media/deinterlacer.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "media/av_error.h"
#include "media/avfilter_library.h"

namespace dvm::media {

std::unique_ptr<Deinterlacer> Deinterlacer::For(Deinterlace mode) {
  switch (mode) {
    case Deinterlace::kFrames:
      return std::make_unique<Deinterlacer>(Rate::kFrames);
    case Deinterlace::kFields:
      return std::make_unique<Deinterlacer>(Rate::kFields);
    case Deinterlace::kOff:
      break;
  }
  return nullptr;
}

const char* DeinterlaceNote(Deinterlace mode) {
  switch (mode) {
    case Deinterlace::kFrames:
      return "deinterlaced (bwdif), one frame per frame, at its first field's time";
    case Deinterlace::kFields:
      return "deinterlaced (bwdif), one frame per field, at twice the frame rate";
    case Deinterlace::kOff:
      break;
  }
  return "read as they are (a moving mouth shows both fields' lines, which the lip fit takes for edges)";
}

void Deinterlacer::Free() {
  graph_.reset();
  source_ = nullptr;
  sink_ = nullptr;
}

void Deinterlacer::Build(const AVFrame* frame, AVRational time_base) {
  Free();
  const AvFilterLibrary& avfilter = AvFilter();
  graph_.reset(avfilter.graph_alloc());
  if (!graph_) throw std::runtime_error("out of memory setting up the deinterlacer");
  // One thread, like the decoder: timings compare with `ffmpeg -threads 1`.
  graph_->nb_threads = 1;
  const AVRational aspect = frame->sample_aspect_ratio.num > 0 ? frame->sample_aspect_ratio : AVRational{1, 1};
  const std::string source_args =
      "video_size=" + std::to_string(frame->width) + "x" + std::to_string(frame->height) +
      ":pix_fmt=" + std::to_string(frame->format) + ":time_base=" + std::to_string(time_base.num) + "/" +
      std::to_string(time_base.den) + ":pixel_aspect=" + std::to_string(aspect.num) + "/" +
      std::to_string(aspect.den);
  const std::string what = "cannot set up the deinterlacer (bwdif) for " + std::to_string(frame->width) + "×" +
                           std::to_string(frame->height) + " frames";
  ThrowIfAvError(avfilter.graph_create_filter(&source_, avfilter.get_by_name("buffer"), "in",
                                              source_args.c_str(), nullptr, graph_.get()),
                 what);
  AVFilterContext* bwdif = nullptr;
  const char* bwdif_args = rate_ == Rate::kFields ? "mode=send_field:parity=auto:deint=interlaced"
                                                  : "mode=send_frame:parity=auto:deint=interlaced";
  ThrowIfAvError(avfilter.graph_create_filter(&bwdif, avfilter.get_by_name("bwdif"), "deinterlace",
                                              bwdif_args, nullptr, graph_.get()),
                 what);
  ThrowIfAvError(avfilter.graph_create_filter(&sink_, avfilter.get_by_name("buffersink"), "out", nullptr,
                                              nullptr, graph_.get()),
                 what);
  ThrowIfAvError(avfilter.link(source_, 0, bwdif, 0), what);
  ThrowIfAvError(avfilter.link(bwdif, 0, sink_, 0), what);
  ThrowIfAvError(avfilter.graph_config(graph_.get(), nullptr), what);
  width_ = frame->width;
  height_ = frame->height;
  format_ = frame->format;
}

void Deinterlacer::Drain() {
  if (!graph_) return;
  ThrowIfAvError(AvFilter().buffersrc_add_frame_flags(source_, nullptr, 0), "cannot flush the deinterlacer");
  while (true) {
    FramePtr frame(av_frame_alloc());
    if (!frame) throw std::runtime_error("out of memory deinterlacing");
    if (AvFilter().buffersink_get_frame(sink_, frame.get()) < 0) break;
    ready_.push_back(std::move(frame));
  }
}

void Deinterlacer::Send(AVFrame* frame, AVRational time_base, long index, double time_ms) {
  if (!graph_ || frame->width != width_ || frame->height != height_ || frame->format != format_) {
    Drain();
    Build(frame, time_base);
  }
  // Filters copy `opaque` to what they make of a frame.
  frame->opaque = reinterpret_cast<void*>(static_cast<intptr_t>(index));
  ThrowIfAvError(AvFilter().buffersrc_add_frame_flags(source_, frame, AV_BUFFERSRC_FLAG_KEEP_REF),
                 "cannot deinterlace a frame");
  sent_.push_back({index, time_ms, 0});
  sent_any_ = true;
}

void Deinterlacer::Flush() {
  Drain();
  Free();
}

bool Deinterlacer::Receive(AVFrame* out, long* index, double* time_ms, double frame_ms, double max_step_ms) {
  av_frame_unref(out);
  if (!ready_.empty()) {
    av_frame_move_ref(out, ready_.front().get());
    ready_.pop_front();
  } else if (sink_ == nullptr || AvFilter().buffersink_get_frame(sink_, out) < 0) {
    return false;
  }
  const long from_index = static_cast<long>(reinterpret_cast<intptr_t>(out->opaque));
  while (sent_.size() > 1 && sent_.front().index != from_index) sent_.pop_front();
  SentFrame& from = sent_.front();
  *index = from.index;
  *time_ms = from.time_ms;
  if (rate_ == Rate::kFields) {
    *index = 2 * from.index + std::min(from.given, 1);
    if (from.given > 0) {
      const double step_ms = sent_.size() > 1 ? sent_[1].time_ms - from.time_ms : 0.0;
      *time_ms += step_ms > 0.0 && step_ms < max_step_ms ? 0.5 * step_ms : 0.5 * frame_ms;
    }
  }
  ++from.given;
  return true;
}

}  // namespace dvm::media
