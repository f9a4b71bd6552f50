#include "media/video_writer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <ostream>
#include <stdexcept>

#include "media/av_error.h"
#include "media/av_handles.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libavutil/rational.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

namespace dvm::media {
namespace {

constexpr int kIoBufferBytes = 1 << 16;

// The MP4 muxer's output: an AVIOContext over the caller's seekable stream. The muxer
// owns nothing of the stream; we own the context and its buffer.
struct OutputFormatDeleter {
  void operator()(AVFormatContext* context) const { avformat_free_context(context); }
};
struct IoContextDeleter {
  void operator()(AVIOContext* context) const {
    av_freep(&context->buffer);  // avio may have replaced the buffer we gave it
    avio_context_free(&context);
  }
};
struct SwsDeleter {
  void operator()(SwsContext* context) const { sws_freeContext(context); }
};
struct SwrDeleter {
  void operator()(SwrContext* context) const { swr_free(&context); }
};

#if LIBAVFORMAT_VERSION_MAJOR >= 61
using IoWriteBuffer = const uint8_t*;
#else
using IoWriteBuffer = uint8_t*;
#endif

int WriteToStream(void* opaque, IoWriteBuffer buffer, int size) {
  auto* out = static_cast<std::ostream*>(opaque);
  out->write(reinterpret_cast<const char*>(buffer), size);
  return *out ? size : AVERROR(EIO);
}

int64_t SeekStream(void* opaque, int64_t offset, int whence) {
  auto* out = static_cast<std::ostream*>(opaque);
  if (whence & AVSEEK_SIZE) {
    const std::streampos here = out->tellp();
    out->seekp(0, std::ios::end);
    const std::streampos end = out->tellp();
    out->seekp(here);
    return *out ? static_cast<int64_t>(end) : AVERROR(EIO);
  }
  const int origin = whence & ~AVSEEK_FORCE;
  const std::ios::seekdir dir = origin == SEEK_CUR   ? std::ios::cur
                                : origin == SEEK_END ? std::ios::end
                                                     : std::ios::beg;
  out->seekp(offset, dir);
  return *out ? static_cast<int64_t>(out->tellp()) : AVERROR(EIO);
}

bool SampleRateSupported(const AVCodec* codec, int rate) {
  if (codec->supported_samplerates == nullptr) return true;
  for (const int* r = codec->supported_samplerates; *r != 0; ++r) {
    if (*r == rate) return true;
  }
  return false;
}

// The smallest rate the encoder takes that is at least `rate` (else its largest).
int NearestSupportedRate(const AVCodec* codec, int rate) {
  int best = 0;
  int largest = 0;
  for (const int* r = codec->supported_samplerates; *r != 0; ++r) {
    largest = std::max(largest, *r);
    if (*r >= rate && (best == 0 || *r < best)) best = *r;
  }
  return best != 0 ? best : largest;
}

std::vector<float> Resample(const std::vector<float>& in, int in_rate, int out_rate,
                            const std::string& name) {
  AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  SwrContext* raw = nullptr;
  ThrowIfAvError(swr_alloc_set_opts2(&raw, &mono, AV_SAMPLE_FMT_FLT, out_rate, &mono,
                                     AV_SAMPLE_FMT_FLT, in_rate, 0, nullptr),
                 "cannot set up audio resampling for '" + name + "'");
  std::unique_ptr<SwrContext, SwrDeleter> swr(raw);
  ThrowIfAvError(swr_init(swr.get()), "cannot set up audio resampling for '" + name + "'");
  const int capacity = swr_get_out_samples(swr.get(), static_cast<int>(in.size())) + 64;
  std::vector<float> out(static_cast<size_t>(capacity));
  uint8_t* out_planes[] = {reinterpret_cast<uint8_t*>(out.data())};
  const uint8_t* in_planes[] = {reinterpret_cast<const uint8_t*>(in.data())};
  const int converted = ThrowIfAvError(
      swr_convert(swr.get(), out_planes, capacity, in_planes, static_cast<int>(in.size())),
      "cannot resample the audio for '" + name + "'");
  uint8_t* tail_planes[] = {reinterpret_cast<uint8_t*>(out.data() + converted)};
  const int tail = ThrowIfAvError(swr_convert(swr.get(), tail_planes, capacity - converted, nullptr, 0),
                                  "cannot resample the audio for '" + name + "'");
  out.resize(static_cast<size_t>(converted + tail));
  return out;
}

}  // namespace

double FrameRate::FrameTimeMs(long index) const {
  return static_cast<double>(index) * 1000.0 * den / num;
}

bool FrameRate::IsValid(std::string* why) const {
  if (num > 0 && den > 0 && num <= 1000 * den) return true;
  if (why) *why = "frame rate must be a positive ratio of at most 1000 frames/s";
  return false;
}

FrameRate FrameRateFromFps(double fps) {
  if (!(fps > 0.0 && fps <= 1000.0)) {
    throw std::invalid_argument("frame rate must lie in (0, 1000] frames/s, not " +
                                std::to_string(fps));
  }
  if (std::abs(fps - std::round(fps)) < 1e-9) return {static_cast<int>(std::round(fps)), 1};
  const double ntsc = fps * 1.001;
  if (std::abs(ntsc - std::round(ntsc)) < 1e-3) {
    return {static_cast<int>(std::round(ntsc)) * 1000, 1001};
  }
  const AVRational q = av_d2q(fps, 1000);
  return {q.num, q.den};
}

double AudioTrack::duration_ms() const {
  return sample_rate_hz > 0 ? samples.size() * 1000.0 / sample_rate_hz : 0.0;
}

bool VideoWriterOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (width < 2 || height < 2 || width % 2 != 0 || height % 2 != 0 || width > 16384 ||
      height > 16384) {
    return fail("frame size must be even and between 2 and 16384 px, not " +
                std::to_string(width) + "x" + std::to_string(height));
  }
  if (!frame_rate.IsValid(why)) return false;
  if (crf < 0 || crf > 51) return fail("CRF must lie in 0..51, not " + std::to_string(crf));
  if (preset.empty()) return fail("the x264 preset must not be empty");
  if (threads < 0) return fail("encoder threads must be 0 (automatic) or more");
  if (audio_bitrate_bps < 8000) return fail("audio bit rate must be at least 8000 bit/s");
  return true;
}

struct VideoWriter::Impl {
  std::string name;
  VideoWriterOptions options;
  std::unique_ptr<AVIOContext, IoContextDeleter> io;
  std::unique_ptr<AVFormatContext, OutputFormatDeleter> format;
  CodecContextPtr video_codec;
  CodecContextPtr audio_codec;
  AVStream* video_stream = nullptr;
  AVStream* audio_stream = nullptr;
  std::unique_ptr<SwsContext, SwsDeleter> sws;
  AVPixelFormat sws_input = AV_PIX_FMT_NONE;
  FramePtr picture;
  FramePtr sound;
  PacketPtr packet;
  std::vector<float> audio_samples;  // at the encoder's rate
  int audio_rate_hz = 0;
  size_t audio_next = 0;  // first sample not yet encoded
  long frames = 0;
  bool finished = false;

  std::string Context(const std::string& what) const { return what + " '" + name + "'"; }

  void OpenVideo() {
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (codec == nullptr) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
    if (codec == nullptr) throw std::runtime_error(Context("no H.264 encoder to write"));
    video_codec.reset(avcodec_alloc_context3(codec));
    if (!video_codec) throw std::runtime_error(Context("out of memory writing"));
    AVCodecContext* c = video_codec.get();
    c->width = options.width;
    c->height = options.height;
    c->pix_fmt = AV_PIX_FMT_YUV420P;
    c->time_base = AVRational{options.frame_rate.den, options.frame_rate.num};
    c->framerate = AVRational{options.frame_rate.num, options.frame_rate.den};
    c->max_b_frames = 0;
    c->thread_count = options.threads;
    c->colorspace = AVCOL_SPC_SMPTE170M;
    c->color_primaries = AVCOL_PRI_SMPTE170M;
    c->color_trc = AVCOL_TRC_SMPTE170M;
    c->color_range = AVCOL_RANGE_MPEG;
    c->flags |= AV_CODEC_FLAG_BITEXACT;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* settings = nullptr;
    av_dict_set(&settings, "crf", std::to_string(options.crf).c_str(), 0);
    av_dict_set(&settings, "preset", options.preset.c_str(), 0);
  av_dict_set(&settings, "x264-params", "log=1", 0);  // x264's warnings, not its statistics
    const int status = avcodec_open2(c, codec, &settings);
    av_dict_free(&settings);
    ThrowIfAvError(status, Context("cannot open the " + std::string(codec->name) +
                                   " encoder (preset '" + options.preset + "') for"));
    video_stream = avformat_new_stream(format.get(), nullptr);
    if (video_stream == nullptr) throw std::runtime_error(Context("out of memory writing"));
    video_stream->time_base = c->time_base;
    video_stream->avg_frame_rate = c->framerate;
    ThrowIfAvError(avcodec_parameters_from_context(video_stream->codecpar, c),
                   Context("cannot describe the video stream of"));
    picture.reset(av_frame_alloc());
    if (!picture) throw std::runtime_error(Context("out of memory writing"));
    picture->format = c->pix_fmt;
    picture->width = c->width;
    picture->height = c->height;
    ThrowIfAvError(av_frame_get_buffer(picture.get(), 0), Context("out of memory writing"));
  }

  void OpenAudio(const AudioTrack& audio) {
    const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_AAC);
    if (codec == nullptr) throw std::runtime_error(Context("no AAC encoder to write"));
    audio_rate_hz = audio.sample_rate_hz;
    if (SampleRateSupported(codec, audio_rate_hz)) {
      audio_samples = audio.samples;
    } else {
      audio_rate_hz = NearestSupportedRate(codec, audio.sample_rate_hz);
      audio_samples = Resample(audio.samples, audio.sample_rate_hz, audio_rate_hz, name);
    }
    audio_codec.reset(avcodec_alloc_context3(codec));
    if (!audio_codec) throw std::runtime_error(Context("out of memory writing"));
    AVCodecContext* c = audio_codec.get();
    c->sample_fmt = AV_SAMPLE_FMT_FLTP;  // mono: planar and packed are the same bytes
    c->sample_rate = audio_rate_hz;
    av_channel_layout_default(&c->ch_layout, 1);
    c->bit_rate = options.audio_bitrate_bps;
    c->time_base = AVRational{1, audio_rate_hz};
    c->flags |= AV_CODEC_FLAG_BITEXACT;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    ThrowIfAvError(avcodec_open2(c, codec, nullptr), Context("cannot open the AAC encoder for"));
    audio_stream = avformat_new_stream(format.get(), nullptr);
    if (audio_stream == nullptr) throw std::runtime_error(Context("out of memory writing"));
    audio_stream->time_base = c->time_base;
    ThrowIfAvError(avcodec_parameters_from_context(audio_stream->codecpar, c),
                   Context("cannot describe the audio stream of"));
    sound.reset(av_frame_alloc());
    if (!sound) throw std::runtime_error(Context("out of memory writing"));
  }

  // Sends `frame` (null: drain) and writes every packet the encoder returns.
  void Encode(AVCodecContext* codec, AVStream* stream, AVFrame* frame) {
    ThrowIfAvError(avcodec_send_frame(codec, frame), Context("cannot encode"));
    while (true) {
      const int status = avcodec_receive_packet(codec, packet.get());
      if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return;
      ThrowIfAvError(status, Context("cannot encode"));
      av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      ThrowIfAvError(av_interleaved_write_frame(format.get(), packet.get()),
                     Context("cannot write"));
    }
  }

  // Encodes whole encoder frames of audio up to sample `until` (the final call passes
  // the end, whose last frame may be short).
  void EncodeAudioUntil(size_t until) {
    if (!audio_codec) return;
    until = std::min(until, audio_samples.size());
    const size_t frame_size =
        audio_codec->frame_size > 0 ? static_cast<size_t>(audio_codec->frame_size) : 1024;
    while (audio_next < until) {
      const size_t count = std::min(frame_size, audio_samples.size() - audio_next);
      if (audio_next + count > until && until < audio_samples.size()) return;
      av_frame_unref(sound.get());
      sound->format = audio_codec->sample_fmt;
      sound->sample_rate = audio_rate_hz;
      sound->nb_samples = static_cast<int>(count);
      ThrowIfAvError(av_channel_layout_copy(&sound->ch_layout, &audio_codec->ch_layout),
                     Context("out of memory writing"));
      ThrowIfAvError(av_frame_get_buffer(sound.get(), 0), Context("out of memory writing"));
      std::memcpy(sound->data[0], audio_samples.data() + audio_next, count * sizeof(float));
      sound->pts = static_cast<int64_t>(audio_next);
      Encode(audio_codec.get(), audio_stream, sound.get());
      audio_next += count;
    }
  }

  void ConvertPicture(const VideoFrame& frame) {
    const AVPixelFormat input =
        frame.format == PixelFormat::kGray8 ? AV_PIX_FMT_GRAY8 : AV_PIX_FMT_BGR24;
    if (!sws || sws_input != input) {
      // Bit-exact, accurately rounded conversion: the same frame gives the same bytes on
      // every CPU, so renders with one seed are identical files.
      sws.reset(sws_getContext(frame.width, frame.height, input, options.width, options.height,
                               AV_PIX_FMT_YUV420P,
                               SWS_BILINEAR | SWS_ACCURATE_RND | SWS_BITEXACT, nullptr,
                               nullptr, nullptr));
      if (!sws) throw std::runtime_error(Context("cannot set up colour conversion for"));
      sws_input = input;
    }
    ThrowIfAvError(av_frame_make_writable(picture.get()), Context("out of memory writing"));
    const uint8_t* source[] = {frame.pixels.data()};
    const int stride[] = {frame.width * ChannelCount(frame.format)};
    sws_scale(sws.get(), source, stride, 0, frame.height, picture->data, picture->linesize);
  }
};

VideoWriter::VideoWriter(std::ostream& out, const VideoWriterOptions& options,
                         const AudioTrack* audio, std::string name)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.name = std::move(name);
  m.options = options;
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument(m.Context("video options for") + ": " + why);
  if (audio != nullptr) {
    if (audio->sample_rate_hz <= 0) {
      throw std::invalid_argument(m.Context("audio for") + ": sample rate must be positive");
    }
    if (audio->samples.empty()) throw std::invalid_argument(m.Context("audio for") + " is empty");
  }

  AVFormatContext* raw_format = nullptr;
  ThrowIfAvError(avformat_alloc_output_context2(&raw_format, nullptr, "mp4", nullptr),
                 m.Context("cannot set up the MP4 muxer for"));
  m.format.reset(raw_format);
  m.format->flags |= AVFMT_FLAG_BITEXACT;  // no library version strings in the file

  auto* buffer = static_cast<unsigned char*>(av_malloc(kIoBufferBytes));
  if (buffer == nullptr) throw std::runtime_error(m.Context("out of memory writing"));
  AVIOContext* io = avio_alloc_context(buffer, kIoBufferBytes, 1, &out, nullptr, WriteToStream,
                                       SeekStream);
  if (io == nullptr) {
    av_free(buffer);
    throw std::runtime_error(m.Context("out of memory writing"));
  }
  m.io.reset(io);
  m.format->pb = io;
  m.format->flags |= AVFMT_FLAG_CUSTOM_IO;

  m.packet.reset(av_packet_alloc());
  if (!m.packet) throw std::runtime_error(m.Context("out of memory writing"));
  m.OpenVideo();
  if (audio != nullptr) m.OpenAudio(*audio);
  // MP4 keeps stream lengths (edit lists) in the movie's time scale, 1/1000 s by default,
  // which would cut the audio to whole ms. A scale that both streams' rates divide keeps
  // every length exact.
  std::int64_t timescale = options.frame_rate.num;
  if (m.audio_codec) timescale = std::lcm(timescale, static_cast<std::int64_t>(m.audio_rate_hz));
  if (timescale > 1000000) timescale = m.audio_codec ? m.audio_rate_hz : options.frame_rate.num;
  AVDictionary* muxer_settings = nullptr;
  av_dict_set_int(&muxer_settings, "movie_timescale", timescale, 0);
  const int status = avformat_write_header(m.format.get(), &muxer_settings);
  av_dict_free(&muxer_settings);
  ThrowIfAvError(status, m.Context("cannot write"));
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::Write(const VideoFrame& frame) {
  Impl& m = *impl_;
  if (m.finished) throw std::logic_error(m.Context("Write after Finish on"));
  const size_t expected = static_cast<size_t>(frame.width) * frame.height * ChannelCount(frame.format);
  if (frame.width != m.options.width || frame.height != m.options.height ||
      frame.pixels.size() != expected) {
    throw std::invalid_argument(m.Context("frame " + std::to_string(m.frames) + " for") + " is " +
                                std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                                " with " + std::to_string(frame.pixels.size()) + " bytes; expected " +
                                std::to_string(m.options.width) + "x" +
                                std::to_string(m.options.height));
  }
  m.ConvertPicture(frame);
  m.picture->pts = m.frames;
  m.Encode(m.video_codec.get(), m.video_stream, m.picture.get());
  ++m.frames;
  // Keep the audio level with the video so the muxer's interleaving queue stays short.
  const double until_s = static_cast<double>(m.frames) * m.options.frame_rate.den / m.options.frame_rate.num;
  m.EncodeAudioUntil(static_cast<size_t>(std::floor(until_s * m.audio_rate_hz)));
}

void VideoWriter::Finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  m.finished = true;
  m.EncodeAudioUntil(m.audio_samples.size());
  m.Encode(m.video_codec.get(), m.video_stream, nullptr);
  if (m.audio_codec) m.Encode(m.audio_codec.get(), m.audio_stream, nullptr);
  ThrowIfAvError(av_write_trailer(m.format.get()), m.Context("cannot finish"));
  avio_flush(m.io.get());
  if (m.io->error < 0) ThrowIfAvError(m.io->error, m.Context("cannot write"));
}

long VideoWriter::frames_written() const { return impl_->frames; }

}  // namespace dvm::media
