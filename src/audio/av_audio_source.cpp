#include "audio/av_audio_source.h"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "media/av_error.h"
#include "media/av_time.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
}

namespace dvm::audio {
namespace {

struct FormatCloser {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct CodecFreer {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct PacketFreer {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct FrameFreer {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct SwrFreer {
  void operator()(SwrContext* s) const { swr_free(&s); }
};

}  // namespace

struct AvAudioSource::State {
  std::unique_ptr<AVFormatContext, FormatCloser> format;
  std::unique_ptr<AVCodecContext, CodecFreer> codec;
  std::unique_ptr<SwrContext, SwrFreer> resampler;
  int stream_index = -1;
  int resampler_rate = 0;
  int channels = 0;
};

AvAudioSource::AvAudioSource(std::string path)
    : path_(std::move(path)), state_(std::make_unique<State>()) {
  const std::string quoted = "'" + path_ + "'";
  // FFmpeg logs its complaints to stderr; library code reports through exceptions only.
  static std::once_flag quiet;
  std::call_once(quiet, [] { av_log_set_level(AV_LOG_QUIET); });
  AVFormatContext* raw = nullptr;
  media::ThrowIfAvError(avformat_open_input(&raw, path_.c_str(), nullptr, nullptr),
                        "cannot open " + quoted);
  state_->format.reset(raw);
  media::ThrowIfAvError(avformat_find_stream_info(raw, nullptr),
                        "cannot read the streams of " + quoted);
  const AVCodec* decoder = nullptr;
  const int index = av_find_best_stream(raw, AVMEDIA_TYPE_AUDIO, -1, -1, &decoder, 0);
  if (index == AVERROR_STREAM_NOT_FOUND) {
    throw std::invalid_argument(quoted + " has no audio stream");
  }
  media::ThrowIfAvError(index, "cannot find an audio decoder for " + quoted);
  state_->stream_index = index;
  const AVStream* stream = raw->streams[index];

  state_->codec.reset(avcodec_alloc_context3(decoder));
  if (!state_->codec) throw std::runtime_error("out of memory opening " + quoted);
  media::ThrowIfAvError(avcodec_parameters_to_context(state_->codec.get(), stream->codecpar),
                        "cannot set up the audio decoder for " + quoted);
  state_->codec->pkt_timebase = stream->time_base;
  media::ThrowIfAvError(avcodec_open2(state_->codec.get(), decoder, nullptr),
                        "cannot open the audio decoder for " + quoted);
}

AvAudioSource::~AvAudioSource() = default;

AudioClip AvAudioSource::ReadAll() {
  const std::string quoted = "'" + path_ + "'";
  AVFormatContext* format = state_->format.get();
  AVCodecContext* codec = state_->codec.get();
  const AVStream* stream = format->streams[state_->stream_index];

  AudioClip clip;
  clip.source_name = path_;
  bool have_start = false;
  std::unique_ptr<AVPacket, PacketFreer> packet(av_packet_alloc());
  std::unique_ptr<AVFrame, FrameFreer> frame(av_frame_alloc());
  if (!packet || !frame) throw std::runtime_error("out of memory reading " + quoted);

  std::vector<float> interleaved;
  auto convert = [&](AVFrame* f) {
    if (f->sample_rate <= 0 || f->ch_layout.nb_channels <= 0) {
      throw std::runtime_error(quoted + ": decoded audio without sample rate or channels");
    }
    const int channels = f->ch_layout.nb_channels;
    if (!state_->resampler) {
      // Converts to interleaved float only; the channels are averaged here, because
      // libswresample's own downmix weights them by 1/sqrt(2) rather than 1/n.
      SwrContext* swr = nullptr;
      media::ThrowIfAvError(
          swr_alloc_set_opts2(&swr, &f->ch_layout, AV_SAMPLE_FMT_FLT, f->sample_rate, &f->ch_layout,
                              static_cast<AVSampleFormat>(f->format), f->sample_rate, 0, nullptr),
          "cannot set up the sample conversion for " + quoted);
      state_->resampler.reset(swr);
      media::ThrowIfAvError(swr_init(swr), "cannot set up the sample conversion for " + quoted);
      state_->resampler_rate = f->sample_rate;
      state_->channels = channels;
      clip.sample_rate_hz = f->sample_rate;
    } else if (f->sample_rate != state_->resampler_rate || channels != state_->channels) {
      throw std::runtime_error(quoted + ": the audio sample rate or channel count changes mid-stream");
    }
    if (!have_start) {
      const int64_t pts = f->best_effort_timestamp != AV_NOPTS_VALUE ? f->best_effort_timestamp
                                                                      : stream->start_time;
      clip.start_ms = pts != AV_NOPTS_VALUE ? media::TimestampToMs(pts, stream->time_base) : 0.0;
      have_start = true;
    }
    const int capacity = swr_get_out_samples(state_->resampler.get(), f->nb_samples);
    interleaved.resize(static_cast<size_t>(std::max(capacity, 0)) * static_cast<size_t>(channels));
    auto* out = reinterpret_cast<uint8_t*>(interleaved.data());
    const int got = media::ThrowIfAvError(
        swr_convert(state_->resampler.get(), &out, capacity,
                    const_cast<const uint8_t**>(f->extended_data), f->nb_samples),
        "cannot convert the audio of " + quoted);
    const float scale = 1.0f / static_cast<float>(channels);
    for (int i = 0; i < got; ++i) {
      float sum = 0.0f;
      for (int c = 0; c < channels; ++c) sum += interleaved[static_cast<size_t>(i * channels + c)];
      clip.samples.push_back(sum * scale);
    }
  };

  auto drain = [&] {
    for (;;) {
      const int status = avcodec_receive_frame(codec, frame.get());
      if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return;
      media::ThrowIfAvError(status, "cannot decode the audio of " + quoted);
      convert(frame.get());
      av_frame_unref(frame.get());
    }
  };

  for (;;) {
    const int status = av_read_frame(format, packet.get());
    if (status == AVERROR_EOF) break;
    media::ThrowIfAvError(status, "cannot read " + quoted);
    if (packet->stream_index == state_->stream_index) {
      const int sent = avcodec_send_packet(codec, packet.get());
      av_packet_unref(packet.get());
      media::ThrowIfAvError(sent, "cannot decode the audio of " + quoted + " (corrupt data)");
      drain();
    } else {
      av_packet_unref(packet.get());
    }
  }
  media::ThrowIfAvError(avcodec_send_packet(codec, nullptr), "cannot flush the decoder of " + quoted);
  drain();

  if (clip.samples.empty()) throw std::invalid_argument(quoted + " has no audio samples");
  // Containers that state a duration in their header let a cut-off file be told from a
  // short one.
  if (stream->duration != AV_NOPTS_VALUE && stream->duration > 0) {
    const double declared_ms = media::TimestampToMs(stream->duration, stream->time_base);
    if (clip.DurationMs() < 0.9 * declared_ms - 100.0) {
      throw std::runtime_error(quoted + " is truncated: its header declares " +
                               std::to_string(std::lround(declared_ms)) + " ms of audio, " +
                               std::to_string(std::lround(clip.DurationMs())) +
                               " ms could be decoded");
    }
  }
  return clip;
}

}  // namespace dvm::audio
