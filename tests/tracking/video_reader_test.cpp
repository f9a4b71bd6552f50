#include "media/video_reader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <deque>
#include <iterator>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "io/atomic_file.h"
#include "media/capture_frames.h"
#include "media/video_writer.h"

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/display.h>
}
#include "tracking/video_fixtures.h"

namespace dvm::media {
namespace {

namespace fs = std::filesystem;
using dvm::testing::ScratchDir;
using dvm::testing::Y4mStream;

// Writes `frames` (all of the first one's size) as an H.264 MP4 at CRF 10 with dvm's writer.
void WriteClip(const fs::path& path, const std::vector<VideoFrame>& frames) {
  VideoWriterOptions options;
  options.width = frames.front().width;
  options.height = frames.front().height;
  options.crf = 10;
  io::AtomicFile file(path.string());
  VideoWriter writer(file.stream(), options, nullptr, path.string());
  for (const VideoFrame& frame : frames) writer.Write(frame);
  writer.Finish();
  file.Commit();
}

VideoFrame GrayFrame(int width, int height, uint8_t level) {
  VideoFrame frame;
  frame.width = width;
  frame.height = height;
  frame.format = PixelFormat::kGray8;
  frame.pixels.assign(static_cast<size_t>(width) * height, level);
  return frame;
}

// Frames whose gray level encodes their index: 20 + 10 k.
std::string WriteLevels(const fs::path& path, int frames) {
  std::vector<VideoFrame> clip;
  for (int k = 0; k < frames; ++k) clip.push_back(GrayFrame(64, 48, static_cast<uint8_t>(20 + 10 * k)));
  WriteClip(path, clip);
  return path.string();
}

double Mean(const VideoFrame& frame) {
  double sum = 0.0;
  for (uint8_t p : frame.pixels) sum += p;
  return sum / static_cast<double>(frame.pixels.size());
}

TEST(VideoReader, FileFramesCarryStreamTimestampsAndIndices) {
  ScratchDir dir;
  const std::string path = WriteLevels(dir.path() / "levels.mp4", 12);
  FrameSourceOptions options;
  options.format = PixelFormat::kGray8;
  auto source = OpenFrameSource(path, options);
  EXPECT_NEAR(source->nominal_fps(), 25.0, 1e-6);
  EXPECT_NEAR(source->stream_start_ms(), 0.0, 1e-6);
  EXPECT_FALSE(source->live());
  VideoFrame frame;
  int count = 0;
  while (source->Next(&frame)) {
    EXPECT_EQ(frame.width, 64);
    EXPECT_EQ(frame.height, 48);
    EXPECT_EQ(frame.frame_index, count);
    EXPECT_NEAR(frame.pts_ms, 40.0 * count, 1e-6);
    EXPECT_NEAR(Mean(frame), 20.0 + 10.0 * count, 2.0);
    ++count;
  }
  EXPECT_EQ(count, 12);
  EXPECT_EQ(source->report().frames_delivered, 12);
  EXPECT_EQ(source->report().frames_damaged, 0);
}

TEST(VideoReader, BgrFramesArePackedRowsOfThreeBytes) {
  ScratchDir dir;
  const std::string path = WriteLevels(dir.path() / "levels.mp4", 3);
  auto source = OpenFrameSource(path, FrameSourceOptions{});
  VideoFrame frame;
  ASSERT_TRUE(source->Next(&frame));
  ASSERT_EQ(frame.pixels.size(), 64u * 48u * 3u);
  EXPECT_EQ(frame.format, PixelFormat::kBgr24);
  EXPECT_NEAR(Mean(frame), 20.0, 2.5);
}

// A 64×48 clip (3 frames) with a bright pink block (BGR 150, 150, 255; luma 181) in the
// top-left corner of a dark grey frame (luma 60): every turn or stretch moves or reshapes
// it, in luma and in chroma.
void WriteBlock(const fs::path& path) {
  VideoFrame frame;
  frame.width = 64;
  frame.height = 48;
  frame.format = PixelFormat::kBgr24;
  frame.pixels.assign(64 * 48 * 3, 60);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 24; ++x) {
      uint8_t* p = &frame.pixels[(static_cast<size_t>(y) * 64 + x) * 3];
      p[0] = 150;
      p[1] = 150;
      p[2] = 255;
    }
  }
  WriteClip(path, {frame, frame, frame});
}

bool HaveFfmpeg() { return std::system("ffmpeg -version > /dev/null 2>&1") == 0; }

bool RunFfmpeg(const std::string& arguments) {
  const std::string command = "ffmpeg -nostdin -v error -y " + arguments;
  const bool ok = std::system(command.c_str()) == 0;
  if (!ok) ADD_FAILURE() << command;
  return ok;
}

// The block clip in 4:2:0 (WriteBlock) and in 4:2:2: 4:2:0 planes are turned before
// conversion, 4:2:2 ones cannot keep their format through a quarter turn, so their
// converted picture is turned instead.
bool WriteBlocks(const fs::path& yuv420, const fs::path& yuv422) {
  WriteBlock(yuv420);
  return RunFfmpeg("-i '" + yuv420.string() + "' -c:v libx264 -pix_fmt yuv422p -crf 5 '" + yuv422.string() + "'");
}

// The first frame of `clip`, gray and BGR, against what ffmpeg itself shows for the file
// (its default autorotation): the block's 64×48 stored frame, or 48×64 when `quarter`.
void ExpectReadAsFfmpegShows(const fs::path& clip, const fs::path& scratch, bool quarter) {
  for (const PixelFormat format : {PixelFormat::kGray8, PixelFormat::kBgr24}) {
    const bool bgr = format == PixelFormat::kBgr24;
    SCOPED_TRACE(bgr ? "BGR" : "gray");
    ASSERT_TRUE(RunFfmpeg("-i '" + clip.string() + "' -frames:v 1 -f rawvideo -pix_fmt " +
                          (bgr ? "bgr24" : "gray") + " '" + scratch.string() + "'"));
    std::ifstream in(scratch, std::ios::binary);
    const std::vector<uint8_t> expected((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    FrameSourceOptions options;
    options.format = format;
    auto source = OpenFrameSource(clip.string(), options);
    VideoFrame frame;
    ASSERT_TRUE(source->Next(&frame));
    EXPECT_EQ(frame.width, quarter ? 48 : 64);
    EXPECT_EQ(frame.height, quarter ? 64 : 48);
    ASSERT_EQ(frame.pixels.size(), expected.size());
    double difference = 0.0;
    for (size_t i = 0; i < expected.size(); ++i) difference += std::abs(frame.pixels[i] - expected[i]);
    EXPECT_LT(difference / static_cast<double>(expected.size()), 1.0);
  }
}

// Phones record portrait video as landscape frames with a display matrix that turns them
// a quarter; players and ffmpeg show them upright, and the tracker must see them so (a GRID
// clip stored on its side, its display matrix turning it back, was lost on all 75 frames:
// a face on its side is no frontal face). Each turn's frame is compared with what ffmpeg
// itself shows for the file (its default autorotation).
TEST(VideoReader, FramesComeUprightAsTheirDisplayMatrixTurnsThem) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  ScratchDir dir;
  const fs::path stored = dir.path() / "stored.mp4", stored422 = dir.path() / "stored422.mp4";
  ASSERT_TRUE(WriteBlocks(stored, stored422));
  for (const int turn : {90, 180, 270, -90, -180, -270}) {
    SCOPED_TRACE("rotate=" + std::to_string(std::abs(turn)) + (turn < 0 ? ", 4:2:2" : ", 4:2:0"));
    const fs::path& source_clip = turn < 0 ? stored422 : stored;
    const fs::path turned = dir.path() / ("turned" + std::to_string(turn) + ".mp4");
    ASSERT_TRUE(RunFfmpeg("-i '" + source_clip.string() + "' -c copy -metadata:s:v:0 rotate=" +
                          std::to_string(std::abs(turn)) + " '" + turned.string() + "'"));
    // Measured: 0 (the same pictures, byte for byte). A wrong turn moves the block's 384 px
    // by 121 levels of luma (90–195 in each colour), ≥ 30 on average; a chroma plane left
    // unturned differs by 4.6.
    ExpectReadAsFfmpegShows(turned, dir.path() / "shown.raw", std::abs(turn) != 180);
  }
}

// Copies the video stream of `in` into the MP4 `out` with a display matrix turning it by
// `rotation_deg` counter-clockwise and mirroring it (av_display_matrix_flip), as some front
// cameras tag their recordings; ffmpeg 5.1's command line cannot write a mirror.
bool WriteWithDisplayMatrix(const fs::path& in_path, const fs::path& out_path, double rotation_deg, bool hflip,
                            bool vflip) {
  AVFormatContext* in = nullptr;
  if (avformat_open_input(&in, in_path.c_str(), nullptr, nullptr) < 0) return false;
  bool ok = avformat_find_stream_info(in, nullptr) >= 0;
  const int video = ok ? av_find_best_stream(in, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0) : -1;
  AVFormatContext* out = nullptr;
  ok = video >= 0 && avformat_alloc_output_context2(&out, nullptr, "mp4", out_path.c_str()) >= 0;
  AVStream* stream = ok ? avformat_new_stream(out, nullptr) : nullptr;
  ok = stream != nullptr && avcodec_parameters_copy(stream->codecpar, in->streams[video]->codecpar) >= 0;
  if (ok) {
    stream->codecpar->codec_tag = 0;
    stream->time_base = in->streams[video]->time_base;
    auto* matrix = reinterpret_cast<int32_t*>(
        av_stream_new_side_data(stream, AV_PKT_DATA_DISPLAYMATRIX, 9 * sizeof(int32_t)));
    ok = matrix != nullptr;
    if (ok) {
      av_display_rotation_set(matrix, rotation_deg);
      av_display_matrix_flip(matrix, hflip ? 1 : 0, vflip ? 1 : 0);
    }
  }
  ok = ok && avio_open(&out->pb, out_path.c_str(), AVIO_FLAG_WRITE) >= 0 && avformat_write_header(out, nullptr) >= 0;
  AVPacket* packet = av_packet_alloc();
  while (ok && av_read_frame(in, packet) >= 0) {
    if (packet->stream_index == video) {
      packet->stream_index = 0;
      av_packet_rescale_ts(packet, in->streams[video]->time_base, stream->time_base);
      ok = av_interleaved_write_frame(out, packet) >= 0;
    }
    av_packet_unref(packet);
  }
  av_packet_free(&packet);
  if (ok) ok = av_write_trailer(out) >= 0;
  if (out != nullptr) {
    if (out->pb != nullptr) avio_closep(&out->pb);
    avformat_free_context(out);
  }
  avformat_close_input(&in);
  return ok;
}

// A display matrix may mirror as well as turn (some front cameras tag their recordings so).
// Read as a turn alone, a mirror came out turned upside down (av_display_rotation_get
// reads a plain mirror as 180°): GRID's bbaf2n so tagged tracked with its lips swapped,
// upper 11.4 px and lower 5.6 for the clip's 5.6 and 10.6. Every turn with and without a
// mirror is compared with what ffmpeg itself shows for the file.
TEST(VideoReader, FramesComeAsTheirDisplayMatrixMirrorsThem) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  ScratchDir dir;
  const fs::path stored = dir.path() / "stored.mp4", stored422 = dir.path() / "stored422.mp4";
  ASSERT_TRUE(WriteBlocks(stored, stored422));
  for (const fs::path& source_clip : {stored, stored422}) {
    for (const double rotation : {0.0, 90.0, 180.0, 270.0}) {
      for (const bool hflip : {false, true}) {
        for (const bool vflip : {false, true}) {
          SCOPED_TRACE(source_clip.filename().string() + " rotation " + std::to_string(rotation) +
                       (hflip ? " hflip" : "") + (vflip ? " vflip" : ""));
          const fs::path tagged = dir.path() / "tagged.mp4";
          ASSERT_TRUE(WriteWithDisplayMatrix(source_clip, tagged, rotation, hflip, vflip));
          // Measured: 0 in all 64 (byte for byte what ffmpeg shows); read as turns alone, the
          // 32 mirrored ones differed by 30–31 levels on average.
          ExpectReadAsFfmpegShows(tagged, dir.path() / "shown.raw", rotation == 90.0 || rotation == 270.0);
        }
      }
    }
  }
}

// Pixels that are not square are resampled to square ones, the one dimension stretched:
// the block (24×16 px of the upright picture) keeps its shape whichever way the stored
// clip squeezed it, and the report says so.
TEST(VideoReader, FramesWithPixelsThatAreNotSquareAreResampledToSquareOnes) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  ScratchDir dir;
  const fs::path stored = dir.path() / "stored.mp4";
  WriteBlock(stored);
  FrameSourceOptions gray;
  gray.format = PixelFormat::kGray8;
  struct Squeeze {
    const char* filter;  // what the anamorphic clip stores
    int width, height;   // what the reader gives
  };
  for (const Squeeze& squeeze : {Squeeze{"scale=48:48,setsar=4/3", 64, 48}, Squeeze{"scale=64:36,setsar=3/4", 64, 48},
                                 Squeeze{"scale=32:48,setsar=2/1", 64, 48}}) {
    SCOPED_TRACE(squeeze.filter);
    const fs::path squeezed = dir.path() / "squeezed.mp4";
    ASSERT_TRUE(RunFfmpeg("-i '" + stored.string() + "' -vf " + squeeze.filter +
                          " -c:v libx264 -crf 5 '" + squeezed.string() + "'"));
    auto source = OpenFrameSource(squeezed.string(), gray);
    VideoFrame frame;
    ASSERT_TRUE(source->Next(&frame));
    ASSERT_EQ(frame.width, squeeze.width);
    ASSERT_EQ(frame.height, squeeze.height);
    // The block's extent, where the picture crosses halfway between its levels.
    int wide = 0, tall = 0;
    for (int x = 0; x < frame.width; ++x) wide += frame.pixels[static_cast<size_t>(8) * frame.width + x] > 120;
    for (int y = 0; y < frame.height; ++y) tall += frame.pixels[static_cast<size_t>(y) * frame.width + 8] > 120;
    EXPECT_NEAR(wide, 24, 1);
    EXPECT_NEAR(tall, 16, 1);
    ASSERT_FALSE(source->report().messages.empty());
    EXPECT_NE(source->report().messages[0].find("not square"), std::string::npos) << source->report().messages[0];
  }
}

// Interlaced frames are deinterlaced by bwdif, as `ffmpeg -vf bwdif` shows them: one frame
// per frame at its first field's time, or one per field at twice the rate, or (off) as
// stored; the report says which. Each is compared, frame by frame, with what ffmpeg itself
// gives for the file. A progressive clip is not touched and says nothing.
TEST(VideoReader, InterlacedFramesAreDeinterlacedAsFfmpegDeinterlacesThem) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  ScratchDir dir;
  // A block moving 3 px a frame (WriteClip's 25 frames/s), woven into interlaced frames at
  // half that rate (the top field from the even frames), so that its two fields differ.
  std::vector<VideoFrame> moving;
  for (int k = 0; k < 8; ++k) {
    VideoFrame frame = GrayFrame(64, 48, 60);
    for (int y = 16; y < 32; ++y) {
      for (int x = 10 + 3 * k; x < 30 + 3 * k; ++x) frame.pixels[static_cast<size_t>(y) * 64 + x] = 200;
    }
    moving.push_back(frame);
  }
  const fs::path progressive = dir.path() / "progressive.mp4", interlaced = dir.path() / "interlaced.mp4";
  WriteClip(progressive, moving);
  ASSERT_TRUE(RunFfmpeg("-i '" + progressive.string() + "' -vf tinterlace=mode=interleave_top -flags +ildct+ilme " +
                        "-c:v libx264 -crf 5 -x264-params tff=1 '" + interlaced.string() + "'"));
  struct Mode {
    Deinterlace deinterlace;
    const char* filter;  // what ffmpeg is asked for the same frames
    size_t frames;
    double step_ms;
    const char* said;
  };
  for (const Mode& mode : {Mode{Deinterlace::kFrames, "-vf bwdif=mode=send_frame", 4, 80.0, "one frame per frame"},
                           Mode{Deinterlace::kFields, "-vf bwdif=mode=send_field", 8, 40.0, "one frame per field"},
                           Mode{Deinterlace::kOff, "", 4, 80.0, "read as they are"}}) {
    SCOPED_TRACE(mode.said);
    const fs::path shown = dir.path() / "shown.raw";
    ASSERT_TRUE(RunFfmpeg("-i '" + interlaced.string() + "' " + mode.filter + " -f rawvideo -pix_fmt gray '" +
                          shown.string() + "'"));
    std::ifstream in(shown, std::ios::binary);
    const std::vector<uint8_t> expected((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_EQ(expected.size(), mode.frames * 64 * 48);
    FrameSourceOptions options;
    options.format = PixelFormat::kGray8;
    options.deinterlace = mode.deinterlace;
    auto source = OpenFrameSource(interlaced.string(), options);
    VideoFrame frame;
    size_t count = 0;
    double difference = 0.0, combing = 0.0;
    while (source->Next(&frame)) {
      ASSERT_LT(count, mode.frames);
      EXPECT_EQ(frame.frame_index, static_cast<long>(count));
      EXPECT_NEAR(frame.pts_ms, mode.step_ms * static_cast<double>(count), 0.01);
      ASSERT_EQ(frame.pixels.size(), 64u * 48u);
      for (size_t i = 0; i < frame.pixels.size(); ++i) {
        difference += std::abs(frame.pixels[i] - expected[count * 64 * 48 + i]);
      }
      // Combing: how far each row of the block's band lies from the mean of its neighbours.
      for (int y = 17; y < 31; ++y) {
        for (int x = 0; x < 64; ++x) {
          const auto at = [&](int row) { return static_cast<double>(frame.pixels[static_cast<size_t>(row) * 64 + x]); };
          combing += std::abs(at(y) - 0.5 * (at(y - 1) + at(y + 1)));
        }
      }
      ++count;
    }
    EXPECT_EQ(count, mode.frames);
    // Measured: 0 (byte for byte what ffmpeg gives) in every mode.
    EXPECT_LT(difference / static_cast<double>(expected.size()), 0.5);
    // Measured, grey levels a pixel: 13.1 as stored, 1.1 deinterlaced (either way).
    const double comb = combing / static_cast<double>(count) / (14 * 64);
    if (mode.deinterlace == Deinterlace::kOff) {
      EXPECT_GT(comb, 5.0);
    } else {
      EXPECT_LT(comb, 5.0);
    }
    const std::vector<std::string>& messages = source->report().messages;
    ASSERT_EQ(messages.size(), 1u);
    EXPECT_NE(messages[0].find("interlaced"), std::string::npos) << messages[0];
    EXPECT_NE(messages[0].find(mode.said), std::string::npos) << messages[0];
  }
  FrameSourceOptions fields;
  fields.deinterlace = Deinterlace::kFields;
  auto source = OpenFrameSource(progressive.string(), fields);
  VideoFrame frame;
  long count = 0;
  while (source->Next(&frame)) ++count;
  EXPECT_EQ(count, 8);
  EXPECT_TRUE(source->report().messages.empty()) << source->report().messages.front();
}

// Two interlaced MPEG-TS recordings joined end to end (`cat a.ts b.ts`, as broadcast
// captures are): the frame size changes, so the deinterlacer starts again, and the
// timestamps start again. Every frame comes out, in order, numbered and timed after its
// own frame: 4 + 4 frames, or 8 + 8 fields at half-frame steps.
TEST(VideoReader, JoinedInterlacedRecordingsKeepEveryFrame) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  ScratchDir dir;
  const fs::path joined = dir.path() / "joined.ts";
  for (const char* size : {"64x48", "80x64"}) {
    const fs::path part = dir.path() / (std::string(size) + ".ts");
    ASSERT_TRUE(RunFfmpeg(std::string("-f lavfi -i testsrc=size=") + size + ":rate=25 -t 0.32 " +
                          "-vf tinterlace=mode=interleave_top -flags +ildct+ilme -c:v libx264 " +
                          "-x264-params tff=1 -f mpegts '" + part.string() + "'"));
    std::ifstream in(part, std::ios::binary);
    std::ofstream(joined, std::ios::binary | std::ios::app) << in.rdbuf();
  }
  for (const Deinterlace mode : {Deinterlace::kFrames, Deinterlace::kFields}) {
    const bool fields = mode == Deinterlace::kFields;
    SCOPED_TRACE(fields ? "fields" : "frames");
    FrameSourceOptions options;
    options.format = PixelFormat::kGray8;
    options.deinterlace = mode;
    auto source = OpenFrameSource(joined.string(), options);
    VideoFrame frame;
    std::vector<VideoFrame> got;
    while (source->Next(&frame)) got.push_back(frame);
    const size_t per_part = fields ? 8 : 4;
    ASSERT_EQ(got.size(), 2 * per_part);
    const double first_ms = got[0].pts_ms, step_ms = fields ? 40.0 : 80.0;
    for (size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].frame_index, static_cast<long>(k));
      EXPECT_EQ(got[k].width, k < per_part ? 64 : 80);
      EXPECT_NEAR(got[k].pts_ms, first_ms + step_ms * static_cast<double>(k % per_part), 0.01) << k;
    }
  }
}

// Interlaced frames that bwdif cannot take (fewer than 4 rows) are read as they are, and
// said so: one frame per frame, at the frame rate, even when fields were asked for (the
// rate read 50 frames/s for these 25 before).
TEST(VideoReader, InterlacedFramesBwdifCannotTakeAreReadAsTheyAre) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  ScratchDir dir;
  const fs::path tiny = dir.path() / "tiny.mkv";
  ASSERT_TRUE(RunFfmpeg("-f lavfi -i testsrc=size=32x2:rate=25 -frames:v 6 -c:v rawvideo -pix_fmt yuv420p "
                        "-field_order tt '" + tiny.string() + "'"));
  FrameSourceOptions options;
  options.format = PixelFormat::kGray8;
  options.deinterlace = Deinterlace::kFields;
  auto source = OpenFrameSource(tiny.string(), options);
  VideoFrame frame;
  long count = 0;
  while (source->Next(&frame)) {
    EXPECT_EQ(frame.frame_index, count);
    EXPECT_NEAR(frame.pts_ms, 40.0 * static_cast<double>(count), 0.01);
    EXPECT_EQ(frame.height, 2);
    ++count;
  }
  EXPECT_EQ(count, 6);
  EXPECT_NEAR(source->nominal_fps(), 25.0, 0.01);
  const std::vector<std::string>& messages = source->report().messages;
  ASSERT_EQ(messages.size(), 1u);
  EXPECT_NE(messages[0].find("read as they are"), std::string::npos) << messages[0];
}

// A capture card gives woven interlaced buffers (V4L2_FIELD_INTERLACED*) though the V4L2
// source asks for progressive frames: what the source makes of each buffer (CaptureFrames)
// deinterlaces them as `ffmpeg -vf bwdif` does the same bytes, in either field order, one
// frame per buffer or one per field; off, they are read as they are. Buffers with the two
// fields one after the other (V4L2_FIELD_SEQ_TB/BT: the older field's rows first), and
// fields in buffers of their own (V4L2_FIELD_ALTERNATE: both fields of a frame numbered
// alike; here after a lone field, which is left out and said so), give the same frames.
// Buffers are YUYV with padded rows, as drivers give them. ffmpeg is given the same 4:2:2 planes bwdif takes here
// (format=yuv422p: bwdif takes no packed YUYV; for a gray output ffmpeg would convert to gray
// before bwdif, which then rounds some interpolated edge pixels 1 level apart).
TEST(CaptureFrames, WovenBuffersAreDeinterlacedAsFfmpegDeinterlacesThem) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  ScratchDir dir;
  constexpr int kWidth = 64, kHeight = 48, kStride = 2 * kWidth + 16, kBuffers = 5;
  // Moment k: a block 3 px further right each 20 ms; buffer b weaves moments 2b and 2b + 1,
  // the earlier one in the field sent first.
  auto level = [](int moment, int x, int y) {
    return y >= 16 && y < 32 && x >= 10 + 3 * moment && x < 30 + 3 * moment ? 200 : 60;
  };
  for (const bool bottom_first : {false, true}) {
    std::vector<std::vector<uint8_t>> buffers, sequential_buffers, first_fields, second_fields;
    std::string packed;  // the same pictures without the row padding, for ffmpeg
    for (int b = 0; b < kBuffers; ++b) {
      std::vector<uint8_t> bytes(static_cast<size_t>(kStride) * kHeight, 0);
      std::vector<uint8_t> sequential(bytes.size(), 0);
      std::vector<uint8_t> first(bytes.size() / 2, 0), second(bytes.size() / 2, 0);
      for (int y = 0; y < kHeight; ++y) {
        const bool first_field = (y % 2 == 0) != bottom_first;
        const int moment = 2 * b + (first_field ? 0 : 1);
        for (int x = 0; x < kWidth; ++x) {
          bytes[static_cast<size_t>(y) * kStride + 2 * x] = static_cast<uint8_t>(level(moment, x, y));
          bytes[static_cast<size_t>(y) * kStride + 2 * x + 1] = 128;  // U, V
        }
        packed.append(reinterpret_cast<const char*>(&bytes[static_cast<size_t>(y) * kStride]), 2 * kWidth);
        const int row = (first_field ? 0 : kHeight / 2) + y / 2;  // the first field's rows first
        std::copy_n(&bytes[static_cast<size_t>(y) * kStride], kStride, &sequential[static_cast<size_t>(row) * kStride]);
        std::copy_n(&bytes[static_cast<size_t>(y) * kStride], kStride,
                    &(first_field ? first : second)[static_cast<size_t>(y / 2) * kStride]);
      }
      buffers.push_back(std::move(bytes));
      sequential_buffers.push_back(std::move(sequential));
      first_fields.push_back(std::move(first));
      second_fields.push_back(std::move(second));
    }
    const fs::path woven = dir.path() / "woven.yuv";
    std::ofstream(woven, std::ios::binary) << packed;
    struct Mode {
      Deinterlace deinterlace;
      const char* filter;
      size_t frames;
      double step_ms;
      const char* said;
    };
    for (const Mode& mode :
         {Mode{Deinterlace::kFrames, "bwdif=mode=send_frame", kBuffers, 40.0, "one frame per frame"},
          Mode{Deinterlace::kFields, "bwdif=mode=send_field", 2 * kBuffers, 20.0, "one frame per field"},
          Mode{Deinterlace::kOff, "null", kBuffers, 40.0, "read as they are"}}) {
      SCOPED_TRACE(std::string(mode.said) + (bottom_first ? ", bottom field first" : ", top field first"));
      const fs::path shown = dir.path() / "shown.raw";
      ASSERT_TRUE(RunFfmpeg("-f rawvideo -pix_fmt yuyv422 -s 64x48 -r 25 -i '" + woven.string() + "' -vf setfield=" +
                            (bottom_first ? "bff," : "tff,") + "format=yuv422p," + mode.filter +
                            " -f rawvideo -pix_fmt gray '" + shown.string() + "'"));
      std::ifstream in(shown, std::ios::binary);
      const std::vector<uint8_t> expected((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      ASSERT_EQ(expected.size(), mode.frames * kWidth * kHeight);

      for (const char* given : {"woven", "one after the other", "apart"}) {
      SCOPED_TRACE(std::string("fields ") + given);
      const bool sequential = given[0] == 'o', alternate = given[0] == 'a';
      CaptureLayout layout;
      layout.width = kWidth;
      layout.height = kHeight;
      layout.bytes_per_line = kStride;
      layout.woven = !sequential && !alternate;
      layout.sequential = sequential;
      layout.alternate = alternate;
      layout.bottom_field_first = bottom_first && !alternate;
      FrameSourceReport report;
      CaptureFrames frames("v4l2:test", layout, PixelFormat::kGray8, mode.deinterlace, 25.0, &report);
      std::deque<VideoFrame> out;
      // Alternate: a frame's second field alone first, as when its first was dropped.
      if (alternate) frames.AddField(second_fields[0].data(), !bottom_first, -1, -20.0, &out);
      for (int b = 0; b < kBuffers; ++b) {
        const size_t k = static_cast<size_t>(b);
        if (alternate) {
          frames.AddField(first_fields[k].data(), bottom_first, b, 40.0 * b, &out);
          frames.AddField(second_fields[k].data(), !bottom_first, b, 40.0 * b + 20.0, &out);
        } else {
          const std::vector<uint8_t>& bytes = sequential ? sequential_buffers[k] : buffers[k];
          frames.Add(bytes.data(), bytes.size(), b, 40.0 * b, &out);
        }
        // bwdif gives a buffer out when the next one has gone in (each field of it, too).
        if (mode.deinterlace != Deinterlace::kOff) {
          EXPECT_LE(out.size(), static_cast<size_t>(b) * (mode.frames / kBuffers));
        }
      }
      EXPECT_EQ(frames.gives_fields(), mode.deinterlace == Deinterlace::kFields);
      // What the source has not given out when it stops: the last buffer, which bwdif
      // holds for the next (a live source has no end to flush at).
      const size_t held = mode.deinterlace == Deinterlace::kOff ? 0 : mode.frames / kBuffers;
      ASSERT_EQ(out.size(), mode.frames - held);
      double difference = 0.0;
      for (size_t k = 0; k < out.size(); ++k) {
        EXPECT_EQ(out[k].frame_index, static_cast<long>(k));
        EXPECT_NEAR(out[k].pts_ms, mode.step_ms * static_cast<double>(k), 1e-9);
        ASSERT_EQ(out[k].pixels.size(), static_cast<size_t>(kWidth) * kHeight);
        for (size_t i = 0; i < out[k].pixels.size(); ++i) {
          difference += std::abs(out[k].pixels[i] - expected[k * kWidth * kHeight + i]);
        }
      }
      // Measured: 0, byte for byte what ffmpeg gives, in every mode and field order.
      EXPECT_EQ(difference, 0.0);
      ASSERT_EQ(report.messages.size(), alternate ? 2u : 1u);
      EXPECT_NE(report.messages[0].find(mode.said), std::string::npos) << report.messages[0];
      if (alternate) {
        EXPECT_NE(report.messages[1].find("field -1 came without the other field of its frame"), std::string::npos)
            << report.messages[1];
      } else {
        EXPECT_NE(report.messages[0].find(bottom_first ? "bottom field first" : "top field first"), std::string::npos)
            << report.messages[0];
      }
      }
    }
  }
}

TEST(VideoReader, MissingFileNamesIt) {
  try {
    OpenFrameSource("/nonexistent/clip.mp4", FrameSourceOptions{});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/clip.mp4"), std::string::npos) << e.what();
  }
}

TEST(VideoReader, AudioOnlyFileIsNotAVideo) {
  ScratchDir dir;
  const fs::path wav = dir.path() / "tone.wav";
  {
    // 0.1 s of 16-bit mono silence at 8 kHz.
    const uint32_t samples = 800, data = samples * 2;
    std::ofstream out(wav, std::ios::binary);
    auto u32 = [&](uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
    auto u16 = [&](uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
    out << "RIFF";
    u32(36 + data);
    out << "WAVEfmt ";
    u32(16);
    u16(1);
    u16(1);
    u32(8000);
    u32(16000);
    u16(2);
    u16(16);
    out << "data";
    u32(data);
    std::vector<char> zeros(data, 0);
    out.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
  }
  try {
    OpenFrameSource(wav.string(), FrameSourceOptions{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a video"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tone.wav"), std::string::npos) << e.what();
  }
}

TEST(VideoReader, TextFileIsRejectedWithItsName) {
  ScratchDir dir;
  const fs::path text = dir.path() / "notes.mp4";
  std::ofstream(text) << "this is not a video at all\n";
  EXPECT_THROW(
      {
        try {
          OpenFrameSource(text.string(), FrameSourceOptions{});
        } catch (const std::exception& e) {
          EXPECT_NE(std::string(e.what()).find("notes.mp4"), std::string::npos) << e.what();
          throw;
        }
      },
      std::exception);
}

TEST(VideoReader, DamagedDataIsSkippedAndDecodingGoesOn) {
  ScratchDir dir;
  const std::string path = WriteLevels(dir.path() / "levels.mp4", 40);
  std::string bytes = io::ReadFile(path);
  // Garble a stretch in the middle of the media data (the index at the end stays intact).
  const size_t start = bytes.size() / 3, length = bytes.size() / 6;
  for (size_t i = start; i < start + length; ++i) bytes[i] = static_cast<char>(i * 131u + 7u);
  const fs::path broken = dir.path() / "broken.mp4";
  std::ofstream(broken, std::ios::binary) << bytes;
  FrameSourceOptions options;
  options.format = PixelFormat::kGray8;
  auto source = OpenFrameSource(broken.string(), options);
  VideoFrame frame;
  long delivered = 0;
  double last_pts = -1.0;
  EXPECT_NO_THROW({
    while (source->Next(&frame)) {
      EXPECT_GT(frame.pts_ms, last_pts);
      last_pts = frame.pts_ms;
      ++delivered;
    }
  });
  const FrameSourceReport& report = source->report();
  EXPECT_GT(report.frames_damaged, 0);
  EXPECT_FALSE(report.messages.empty());
  EXPECT_GT(delivered, 5);          // frames before and after the damage
  EXPECT_NEAR(last_pts, 39 * 40.0, 1e-6);  // decoding went on to the end
}

TEST(VideoReader, ReadsAY4mStreamFromAFifo) {
  ScratchDir dir;
  const fs::path fifo = dir.path() / "frames.y4m";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string stream = Y4mStream(48, 32, 8, [](int k, int, int) { return 30 + 20 * k; });
  std::thread writer([&] { std::ofstream(fifo, std::ios::binary) << stream; });
  FrameSourceOptions options;
  options.format = PixelFormat::kGray8;
  auto source = OpenFrameSource(fifo.string(), options);
  VideoFrame frame;
  int count = 0;
  while (source->Next(&frame)) {
    EXPECT_NEAR(frame.pts_ms, 40.0 * count, 1e-6);
    EXPECT_NEAR(Mean(frame), 30.0 + 20.0 * count, 1.0);
    ++count;
  }
  writer.join();
  EXPECT_EQ(count, 8);
}

// An MP4 with its index after the data (as dvm's writer, most cameras and encoders leave
// it) cannot be read through a pipe, by ffmpeg either: that is said, with the way round it,
// instead of "no video frame could be decoded".
TEST(VideoReader, AnMp4ThroughAPipeWithItsIndexLastSaysHowToReadIt) {
  ScratchDir dir;
  // Noise, so that the file is larger than what the demuxer buffers (a small one is read
  // whole before the index is needed, and works).
  const std::string file = (dir.path() / "noise.mp4").string();
  {
    std::vector<VideoFrame> clip(10, GrayFrame(160, 120, 0));
    uint32_t state = 12345;
    for (VideoFrame& frame : clip) {
      for (uint8_t& p : frame.pixels) p = static_cast<uint8_t>((state = state * 1664525u + 1013904223u) >> 24);
    }
    WriteClip(file, clip);
  }
  ASSERT_GT(fs::file_size(file), 100000u);
  const fs::path fifo = dir.path() / "noise-fifo.mp4";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // The reader gives up before the end: the writer's pipe then breaks, which must not kill
  // the test.
  const auto broken_pipe = std::signal(SIGPIPE, SIG_IGN);
  std::thread writer([&] {
    std::ifstream in(file, std::ios::binary);
    std::ofstream(fifo, std::ios::binary) << in.rdbuf();
  });
  try {
    auto source = OpenFrameSource(fifo.string(), FrameSourceOptions{});
    VideoFrame frame;
    while (source->Next(&frame)) {
    }
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fifo.string()), std::string::npos) << what;
    EXPECT_NE(what.find("cannot be read through a pipe"), std::string::npos) << what;
    EXPECT_NE(what.find("-movflags +faststart"), std::string::npos) << what;
  }
  writer.join();
  std::signal(SIGPIPE, broken_pipe);
}

TEST(VideoReader, LiveModeDropsWhatASlowConsumerCannotTake) {
  ScratchDir dir;
  const fs::path fifo = dir.path() / "live.y4m";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  constexpr int kFrames = 24;
  const std::string whole = Y4mStream(32, 32, kFrames, [](int k, int, int) { return 10 + 8 * k; });
  const std::string header = whole.substr(0, whole.find('\n') + 1);
  const size_t frame_bytes = (whole.size() - header.size()) / kFrames;
  std::thread writer([&] {  // in real time, 25 frames a second, as `ffmpeg -re` would
    std::ofstream out(fifo, std::ios::binary);
    out << header << std::flush;
    for (int k = 0; k < kFrames; ++k) {
      out.write(whole.data() + header.size() + k * frame_bytes, static_cast<std::streamsize>(frame_bytes));
      out.flush();
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
  });
  FrameSourceOptions options;
  options.format = PixelFormat::kGray8;
  options.live = true;
  auto source = OpenFrameSource(fifo.string(), options);
  EXPECT_TRUE(source->live());
  VideoFrame frame;
  long seen = 0, last_index = -1;
  while (source->Next(&frame)) {
    EXPECT_GT(frame.frame_index, last_index);
    last_index = frame.frame_index;
    ++seen;
    std::this_thread::sleep_for(std::chrono::milliseconds(110));  // a consumer 2.75× too slow
  }
  writer.join();
  const FrameSourceReport& report = source->report();
  EXPECT_EQ(report.frames_delivered, seen);
  EXPECT_GT(report.frames_dropped, 0);
  EXPECT_EQ(seen + report.frames_dropped, kFrames);
  EXPECT_EQ(last_index, kFrames - 1);  // the newest frame is never the one dropped
}

TEST(VideoReader, V4l2WithoutACameraFailsClearly) {
  if (access("/dev/video0", F_OK) == 0) GTEST_SKIP() << "a camera exists here";
  try {
    OpenFrameSource("v4l2:/dev/video0", FrameSourceOptions{});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("v4l2:/dev/video0"), std::string::npos) << e.what();
  }
}

TEST(VideoReader, OptionsSayWhatIsWrong) {
  FrameSourceOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(&why));
  options.capture_fps = 0.0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("fps"), std::string::npos);
  EXPECT_THROW(OpenFrameSource("x.mp4", options), std::invalid_argument);
}

}  // namespace
}  // namespace dvm::media
