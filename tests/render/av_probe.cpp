#include "av_probe.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

namespace dvm::testing {
namespace {

struct Closer {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
  void operator()(AVPacket* p) const { av_packet_free(&p); }
  void operator()(AVFrame* f) const { av_frame_free(&f); }
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

std::unique_ptr<AVFormatContext, Closer> Open(const std::string& path) {
  AVFormatContext* raw = nullptr;
  if (avformat_open_input(&raw, path.c_str(), nullptr, nullptr) < 0) {
    throw std::runtime_error("cannot open " + path);
  }
  std::unique_ptr<AVFormatContext, Closer> format(raw);
  if (avformat_find_stream_info(format.get(), nullptr) < 0) throw std::runtime_error("no stream info in " + path);
  return format;
}

}  // namespace

ProbedVideo ProbeVideo(const std::string& path) {
  auto format = Open(path);
  ProbedVideo out;
  int video = -1;
  for (unsigned s = 0; s < format->nb_streams; ++s) {
    const AVStream* st = format->streams[s];
    out.codecs.push_back(avcodec_get_name(st->codecpar->codec_id));
    if (st->codecpar->codec_type == AVMEDIA_TYPE_VIDEO && video < 0) {
      video = static_cast<int>(s);
      out.time_base_num = st->time_base.num;
      out.time_base_den = st->time_base.den;
      out.frame_rate_num = st->avg_frame_rate.num;
      out.frame_rate_den = st->avg_frame_rate.den;
      out.width = st->codecpar->width;
      out.height = st->codecpar->height;
    }
    if (st->codecpar->codec_type == AVMEDIA_TYPE_AUDIO) {
      out.has_audio = true;
      out.audio_rate_hz = st->codecpar->sample_rate;
      out.audio_samples = av_rescale_q(st->duration, st->time_base, AVRational{1, out.audio_rate_hz});
    }
  }
  std::unique_ptr<AVPacket, Closer> packet(av_packet_alloc());
  while (av_read_frame(format.get(), packet.get()) >= 0) {
    if (packet->stream_index == video) out.video_pts.push_back(packet->pts);
    av_packet_unref(packet.get());
  }
  std::sort(out.video_pts.begin(), out.video_pts.end());
  return out;
}

std::vector<std::uint8_t> DecodeFrameBgr(const std::string& path, int index) {
  auto format = Open(path);
  const AVCodec* codec = nullptr;
  const int video = av_find_best_stream(format.get(), AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  if (video < 0) throw std::runtime_error("no video in " + path);
  std::unique_ptr<AVCodecContext, Closer> decoder(avcodec_alloc_context3(codec));
  avcodec_parameters_to_context(decoder.get(), format->streams[video]->codecpar);
  decoder->thread_count = 1;
  if (avcodec_open2(decoder.get(), codec, nullptr) < 0) throw std::runtime_error("no decoder for " + path);
  std::unique_ptr<AVPacket, Closer> packet(av_packet_alloc());
  std::unique_ptr<AVFrame, Closer> frame(av_frame_alloc());
  int seen = 0;
  bool draining = false;
  while (true) {
    if (!draining) {
      if (av_read_frame(format.get(), packet.get()) < 0) {
        draining = true;
        avcodec_send_packet(decoder.get(), nullptr);
      } else if (packet->stream_index == video) {
        avcodec_send_packet(decoder.get(), packet.get());
        av_packet_unref(packet.get());
      } else {
        av_packet_unref(packet.get());
        continue;
      }
    }
    while (avcodec_receive_frame(decoder.get(), frame.get()) == 0) {
      if (seen++ == index) {
        const int w = frame->width, h = frame->height;
        std::unique_ptr<SwsContext, Closer> sws(
            sws_getContext(w, h, static_cast<AVPixelFormat>(frame->format), w, h, AV_PIX_FMT_BGR24,
                           SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr));
        std::vector<std::uint8_t> bgr(static_cast<size_t>(w) * h * 3);
        uint8_t* dst[] = {bgr.data()};
        const int stride[] = {w * 3};
        sws_scale(sws.get(), frame->data, frame->linesize, 0, h, dst, stride);
        return bgr;
      }
    }
    if (draining) throw std::runtime_error("frame " + std::to_string(index) + " not in " + path);
  }
}

double Psnr(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size() || a.empty()) throw std::invalid_argument("images differ in size");
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = double(a[i]) - b[i];
    sum += d * d;
  }
  const double mse = sum / a.size();
  return mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace dvm::testing
