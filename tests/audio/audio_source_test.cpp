#include "audio/audio_source.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "audio/syllable_corpus.h"
#include "io/atomic_file.h"
#include "test_signals.h"

// libsndfile (1.2) leaks the vorbis_info it set up when sf_open gives up on a corrupt Ogg
// file (BadInputsGiveErrorsNamingTheFile): a leak inside the library, once per such file,
// which LeakSanitizer would otherwise report at exit in the sanitizer build.
extern "C" const char* __lsan_default_suppressions() { return "leak:vorbis_info_init\n"; }

namespace dvm::audio {
namespace {

namespace fs = std::filesystem;
using testing::TempPath;

bool HaveFfmpeg() { return std::system("ffmpeg -version > /dev/null 2>&1") == 0; }

// Makes a file with the ffmpeg program (its own encoders and muxers, not dvm's).
std::string Ffmpeg(const std::string& name, const std::string& arguments) {
  const std::string path = TempPath(name);
  const std::string command = "ffmpeg -nostdin -v error -y " + arguments + " '" + path + "'";
  if (std::system(command.c_str()) != 0) ADD_FAILURE() << "ffmpeg failed: " << command;
  return path;
}

void CopyPrefix(const std::string& from, const std::string& to, double fraction) {
  const std::string bytes = io::ReadFile(from);
  std::ofstream(to, std::ios::binary) << bytes.substr(0, static_cast<size_t>(bytes.size() * fraction));
}

void ExpectErrorNaming(const std::string& path) {
  try {
    ReadAudio(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(fs::path(path).filename().string()), std::string::npos)
        << e.what();
  }
}

TEST(AudioSource, ReadsBackTheWavItWrote) {
  AudioClip clip = testing::Silence(500.0);
  testing::AddVowel(clip, 100.0, 400.0, 0.5);
  const std::string path = TempPath("roundtrip.wav");
  WriteWav(path, clip);
  const AudioClip back = ReadAudio(path);
  ASSERT_EQ(back.samples.size(), clip.samples.size());
  EXPECT_EQ(back.sample_rate_hz, 16000.0);
  EXPECT_EQ(back.start_ms, 0.0);
  EXPECT_EQ(back.source_name, path);
  for (size_t i = 0; i < clip.samples.size(); i += 97) EXPECT_NEAR(back.samples[i], clip.samples[i], 1.0 / 32000);
  EXPECT_NEAR(back.DurationMs(), 500.0, 0.1);
}

TEST(AudioSource, BothReadersAverageChannelsAndAgree) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  // Left 0.6 sin, right 0.2 sin: the mono mix is 0.4 sin.
  const std::string source = "-f lavfi -i aevalsrc='0.6*sin(2*PI*440*t)|0.2*sin(2*PI*440*t)':s=22050:d=0.5";
  const AudioClip wav = ReadAudio(Ffmpeg("stereo.wav", source + " -c:a pcm_s16le"));
  const AudioClip flac = ReadAudio(Ffmpeg("stereo.flac", source));
  const AudioClip mkv = ReadAudio(Ffmpeg("stereo.mkv", source + " -c:a pcm_s16le"));
  for (const AudioClip* clip : {&wav, &flac, &mkv}) {
    EXPECT_EQ(clip->sample_rate_hz, 22050.0) << clip->source_name;
    ASSERT_NEAR(static_cast<double>(clip->samples.size()), 11025.0, 1.0) << clip->source_name;
    float peak = 0.0f;
    for (float v : clip->samples) peak = std::max(peak, std::fabs(v));
    EXPECT_NEAR(peak, 0.4, 0.01) << clip->source_name;
  }
  for (size_t i = 0; i < 11000; i += 101) {
    EXPECT_NEAR(mkv.samples[i], wav.samples[i], 1e-4);
    EXPECT_NEAR(flac.samples[i], wav.samples[i], 1e-4);
  }
}

TEST(AudioSource, ContainerAudioKeepsTheStreamClock) {
  if (!HaveFfmpeg()) GTEST_SKIP() << "ffmpeg not installed";
  // An MKV whose audio starts 0.25 s into the stream clock.
  const std::string path = Ffmpeg("offset.mkv",
      "-f lavfi -i sine=f=300:d=1:sample_rate=16000 -output_ts_offset 0.25 -c:a pcm_s16le");
  const AudioClip clip = ReadAudio(path);
  EXPECT_NEAR(clip.start_ms, 250.0, 1.0);
  EXPECT_NEAR(clip.DurationMs(), 1000.0, 1.0);
  EXPECT_NEAR(clip.SampleTimeMs(16000.0), 1250.0, 1.0);
}

TEST(AudioSource, ReadsTheAudioOfRealVideos) {
  const std::string grid = std::string(DVM_SHARED_MEDIA) + "/grid/id2_vcd_swwp2s.mpg";
  const std::string faces = std::string(DVM_SHARED_MEDIA) + "/faces/pcavs_00015.mp4";
  if (!fs::exists(grid) || !fs::exists(faces)) GTEST_SKIP() << "shared media missing";
  const AudioClip mpg = ReadAudio(grid);  // MPEG-1 program stream, MP2 audio
  EXPECT_EQ(mpg.sample_rate_hz, 44100.0);
  EXPECT_NEAR(mpg.DurationMs(), 3000.0, 100.0);
  EXPECT_GE(mpg.start_ms, 0.0);
  const AudioClip mp4 = ReadAudio(faces);  // H.264 + AAC
  EXPECT_NEAR(mp4.DurationMs(), 7000.0, 150.0);
  EXPECT_GT(mp4.sample_rate_hz, 8000.0);
}

TEST(AudioSource, BadInputsGiveErrorsNamingTheFile) {
  ExpectErrorNaming(TempPath("does_not_exist.wav"));

  const std::string empty = TempPath("empty.wav");
  std::ofstream(empty).close();
  ExpectErrorNaming(empty);

  const std::string text = TempPath("text.wav");
  std::ofstream(text) << "this is not audio\n";
  ExpectErrorNaming(text);

  AudioClip clip = testing::Silence(1000.0);
  testing::AddVowel(clip, 100.0, 900.0, 0.5);
  const std::string wav = TempPath("whole.wav");
  WriteWav(wav, clip);
  const std::string cut_wav = TempPath("cut.wav");
  CopyPrefix(wav, cut_wav, 0.5);
  ExpectErrorNaming(cut_wav);

  const std::string header_only = TempPath("header_only.wav");
  WriteWav(header_only, testing::Silence(0.0));
  ExpectErrorNaming(header_only);

  if (HaveFfmpeg()) {
    ExpectErrorNaming(Ffmpeg("video_only.mkv", "-f lavfi -i testsrc=d=0.2:s=32x32 -an"));
    const std::string mp4 = Ffmpeg("whole.mp4",
        "-f lavfi -i sine=d=2 -f lavfi -i testsrc=d=2:s=32x32 -c:a aac -movflags +faststart");
    const std::string cut_mp4 = TempPath("cut.mp4");
    CopyPrefix(mp4, cut_mp4, 0.5);
    ExpectErrorNaming(cut_mp4);
    const std::string no_index = TempPath("cut_no_index.mp4");
    CopyPrefix(Ffmpeg("late_index.mp4", "-f lavfi -i sine=d=2 -c:a aac"), no_index, 0.5);
    ExpectErrorNaming(no_index);
  }

  const std::string ogg = "/usr/share/gcin-voice/ogg/\xE3\x84\x85\xE3\x84\x9A/3.ogg";  // ㄅㄚ
  if (fs::exists(ogg)) {
    EXPECT_GT(ReadAudio(ogg).samples.size(), 1000u);
    const std::string cut_ogg = TempPath("cut.ogg");
    CopyPrefix(ogg, cut_ogg, 0.6);
    ExpectErrorNaming(cut_ogg);
    std::string bytes = io::ReadFile(ogg);
    for (size_t i = 3000; i < 6000 && i < bytes.size(); i += 7) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
    const std::string corrupt = TempPath("corrupt.ogg");
    std::ofstream(corrupt, std::ios::binary) << bytes;
    ExpectErrorNaming(corrupt);
  }
}

}  // namespace
}  // namespace dvm::audio
