#include "media/video_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../io/temp_dir.h"
#include "av_probe.h"

namespace dvm::media {
namespace {

// A moving diagonal gradient with a bright square: easy to compress, easy to compare.
VideoFrame Pattern(int width, int height, int index) {
  VideoFrame f;
  f.width = width;
  f.height = height;
  f.pixels.resize(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      uint8_t* p = f.pixels.data() + (static_cast<size_t>(y) * width + x) * 3;
      const bool square = std::abs(x - (20 + 2 * index)) < 12 && std::abs(y - height / 2) < 12;
      p[0] = static_cast<uint8_t>(square ? 230 : 40 + (x + y) / 3);
      p[1] = static_cast<uint8_t>(square ? 220 : 80 + x / 3);
      p[2] = static_cast<uint8_t>(square ? 210 : 120 + y / 2);
    }
  }
  return f;
}

AudioTrack Tone(int rate_hz, size_t samples) {
  AudioTrack a;
  a.sample_rate_hz = rate_hz;
  for (size_t i = 0; i < samples; ++i) a.samples.push_back(0.4f * std::sin(2.0 * M_PI * 440.0 * i / rate_hz));
  return a;
}

VideoWriterOptions Sized(int width, int height) {
  VideoWriterOptions options;
  options.width = width;
  options.height = height;
  return options;
}

void Write(const std::string& path, const VideoWriterOptions& options, const AudioTrack* audio, int frames) {
  std::ofstream out(path, std::ios::binary);
  VideoWriter writer(out, options, audio, path);
  for (int i = 0; i < frames; ++i) writer.Write(Pattern(options.width, options.height, i));
  writer.Finish();
  EXPECT_EQ(writer.frames_written(), frames);
}

// pts · time_base == index / fps, exactly, as integers.
void ExpectExactTimestamps(const testing::ProbedVideo& v, FrameRate rate) {
  for (size_t i = 0; i < v.video_pts.size(); ++i) {
    EXPECT_EQ(v.video_pts[i] * v.time_base_num * rate.num,
              static_cast<std::int64_t>(i) * v.time_base_den * rate.den)
        << "frame " << i;
  }
}

TEST(VideoWriter, EveryFrameAtItsExactTimeAndTheWholeAudio) {
  testing::TempDir dir;
  const std::string path = dir.File("a.mp4");
  VideoWriterOptions options = Sized(160, 120);
  const AudioTrack audio = Tone(22050, 37485);  // 1.7 s, past the 1.6 s of video
  Write(path, options, &audio, 40);
  const testing::ProbedVideo v = testing::ProbeVideo(path);
  ASSERT_EQ(v.codecs, (std::vector<std::string>{"h264", "aac"}));
  EXPECT_EQ(v.width, 160);
  EXPECT_EQ(v.height, 120);
  ASSERT_EQ(v.video_pts.size(), 40u);
  ExpectExactTimestamps(v, options.frame_rate);
  EXPECT_EQ(v.frame_rate_num * 1, 25 * v.frame_rate_den);
  EXPECT_EQ(v.audio_rate_hz, 22050);
  EXPECT_EQ(v.audio_samples, 37485);
}

TEST(VideoWriter, PixelsSurviveEncoding) {
  testing::TempDir dir;
  const std::string path = dir.File("q.mp4");
  VideoWriterOptions options = Sized(160, 120);
  options.crf = 16;
  Write(path, options, nullptr, 12);
  const testing::ProbedVideo v = testing::ProbeVideo(path);
  EXPECT_EQ(v.codecs, std::vector<std::string>{"h264"});
  EXPECT_FALSE(v.has_audio);
  for (int index : {0, 7}) {
    EXPECT_GT(testing::Psnr(testing::DecodeFrameBgr(path, index), Pattern(160, 120, index).pixels), 36.0)
        << "frame " << index;
  }
  // A different frame is far off: the comparison can fail.
  EXPECT_LT(testing::Psnr(testing::DecodeFrameBgr(path, 0), Pattern(160, 120, 7).pixels), 30.0);
}

TEST(VideoWriter, NtscRateKeepsExactTimestamps) {
  testing::TempDir dir;
  const std::string path = dir.File("ntsc.mp4");
  VideoWriterOptions options = Sized(64, 48);
  options.frame_rate = FrameRateFromFps(29.97);
  ASSERT_EQ(options.frame_rate.num, 30000);
  ASSERT_EQ(options.frame_rate.den, 1001);
  const AudioTrack audio = Tone(48000, 16000);
  Write(path, options, &audio, 15);
  const testing::ProbedVideo v = testing::ProbeVideo(path);
  ASSERT_EQ(v.video_pts.size(), 15u);
  ExpectExactTimestamps(v, options.frame_rate);
  EXPECT_EQ(v.audio_samples, 16000);
}

TEST(VideoWriter, AudioAtARateAacLacksIsResampled) {
  testing::TempDir dir;
  const std::string path = dir.File("r.mp4");
  VideoWriterOptions options = Sized(64, 48);
  const AudioTrack audio = Tone(11111, 11111);  // 1 s
  Write(path, options, &audio, 26);
  const testing::ProbedVideo v = testing::ProbeVideo(path);
  EXPECT_EQ(v.audio_rate_hz, 12000);
  EXPECT_NEAR(static_cast<double>(v.audio_samples), 12000.0, 2.0);
}

TEST(VideoWriter, SameInputSameBytes) {
  VideoWriterOptions options = Sized(96, 64);
  const AudioTrack audio = Tone(16000, 9000);
  std::string bytes[2];
  for (std::string& b : bytes) {
    std::stringstream out;
    VideoWriter writer(out, options, &audio);
    for (int i = 0; i < 10; ++i) writer.Write(Pattern(96, 64, i));
    writer.Finish();
    b = out.str();
  }
  EXPECT_GT(bytes[0].size(), 1000u);
  EXPECT_EQ(bytes[0], bytes[1]);
}

TEST(VideoWriter, GrayFramesAreAccepted) {
  VideoWriterOptions options = Sized(64, 48);
  std::stringstream out;
  VideoWriter writer(out, options);
  VideoFrame gray;
  gray.width = 64;
  gray.height = 48;
  gray.format = PixelFormat::kGray8;
  gray.pixels.assign(64 * 48, 77);
  writer.Write(gray);
  writer.Finish();
  EXPECT_EQ(writer.frames_written(), 1);
}

TEST(VideoWriter, BadInputIsRejected) {
  std::stringstream out;
  VideoWriterOptions odd;
  odd.width = 65;
  EXPECT_THROW(VideoWriter(out, odd), std::invalid_argument);
  VideoWriterOptions crf;
  crf.crf = 60;
  EXPECT_THROW(VideoWriter(out, crf), std::invalid_argument);
  AudioTrack silent;
  silent.sample_rate_hz = 0;
  silent.samples = {0.0f};
  EXPECT_THROW(VideoWriter(out, VideoWriterOptions{}, &silent), std::invalid_argument);
  AudioTrack empty;
  empty.sample_rate_hz = 16000;
  EXPECT_THROW(VideoWriter(out, VideoWriterOptions{}, &empty), std::invalid_argument);
  VideoWriterOptions small = Sized(64, 48);
  std::stringstream out2;
  VideoWriter writer(out2, small);
  EXPECT_THROW(writer.Write(Pattern(62, 48, 0)), std::invalid_argument);
}

TEST(FrameRate, FromFpsAndFrameTimes) {
  EXPECT_EQ(FrameRateFromFps(25.0).num, 25);
  EXPECT_EQ(FrameRateFromFps(25.0).den, 1);
  const FrameRate half = FrameRateFromFps(12.5);
  EXPECT_EQ(half.num * 2, 25 * half.den);
  EXPECT_EQ(FrameRateFromFps(59.94).num, 60000);
  EXPECT_DOUBLE_EQ((FrameRate{25, 1}.FrameTimeMs(3)), 120.0);
  EXPECT_NEAR((FrameRate{30000, 1001}.FrameTimeMs(30000)), 1001000.0, 1e-6);
  EXPECT_THROW(FrameRateFromFps(0.0), std::invalid_argument);
  EXPECT_THROW(FrameRateFromFps(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace dvm::media
