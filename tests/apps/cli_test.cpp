#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "../io/temp_dir.h"
#include "io/curve_csv.h"
#include "io/labels.h"
#include "run_program.h"

namespace dvm {
namespace {

using testing::RunDvm;

TEST(Cli, HelpListsCommandsAndSucceeds) {
  testing::TempDir dir;
  const auto r = RunDvm("help", dir.path().string());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("synth"), std::string::npos);
  EXPECT_EQ(RunDvm("synth --help", dir.path().string()).exit_code, 0);
  const auto sub = RunDvm("help synth", dir.path().string());
  EXPECT_EQ(sub.exit_code, 0);
  EXPECT_NE(sub.out.find("--pinyin"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwoWithOneLine) {
  testing::TempDir dir;
  const auto unknown = RunDvm("frobnicate", dir.path().string());
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("frobnicate"), std::string::npos);
  const auto missing = RunDvm("synth --pinyin ba1", dir.path().string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("--output"), std::string::npos);
  EXPECT_EQ(RunDvm("synth --bogus -o x.csv", dir.path().string()).exit_code, 2);
  EXPECT_EQ(RunDvm("", dir.path().string()).exit_code, 2);
  // --starts is checked the same way wherever video is tracked.
  if (std::filesystem::exists(std::string(DVM_BIN_DIR) + "/dvm-batch")) {
    for (const char* command : {"track in.mp4 -o t.csv", "train m.tsv -o m.json", "batch m.tsv -o m.json --cache c",
                                "eval --model m.json m.tsv"}) {
      const auto many = RunDvm(std::string(command) + " --starts 10", dir.path().string());
      EXPECT_EQ(many.exit_code, 2) << command;
      EXPECT_NE(many.err.find("--starts"), std::string::npos) << command << ": " << many.err;
    }
  }
}

TEST(Cli, BadInputExitsOneNamingTheFileAndWritesNothing) {
  testing::TempDir dir;
  const std::string bad = dir.File("bad.json");
  std::ofstream(bad) << "{\"format\": \"dvm-model\"}";
  const std::string out = dir.File("out.csv");
  const auto r = RunDvm("synth --model " + bad + " --pinyin ba1 -o " + out, dir.path().string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));

  const auto illegal = RunDvm("synth --pinyin 'ba1 xa1' -o " + out, dir.path().string());
  EXPECT_EQ(illegal.exit_code, 1);
  EXPECT_NE(illegal.err.find("xa1"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, SynthWritesCurvesOnTheLabelsGrid) {
  testing::TempDir dir;
  const std::string labels = dir.File("ni3hao3.TextGrid");
  const std::string out = dir.File("c.csv");
  auto r = RunDvm("synth --pinyin 'ni3 hao3' --syllable-ms 200 --pause-ms 100 --lead-ms 150 "
                  "--fps 50 -o " + out + " --labels-out " + labels,
                  dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const model::Curves c = io::ReadCurves(out);
  ASSERT_EQ(c.parameters.size(), 4u);
  EXPECT_DOUBLE_EQ(c.times_ms.front(), 0.0);
  EXPECT_DOUBLE_EQ(c.times_ms.back(), 150 + 200 + 100 + 200 + 150);
  EXPECT_DOUBLE_EQ(c.times_ms[1], 20.0);
  // The same timeline read back from the labels gives the same curves.
  const std::string again = dir.File("c2.csv");
  r = RunDvm("synth --labels " + labels + " --step-ms 20 -o " + again, dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::Slurp(out), testing::Slurp(again));
}

TEST(Cli, PlotWritesAPng) {
  if (!std::filesystem::exists(std::string(DVM_BIN_DIR) + "/dvm-plot")) GTEST_SKIP();
  testing::TempDir dir;
  const std::string png = dir.File("p.png");
  const auto r = RunDvm("plot --pinyin 'ba1 ma1' -p all -o " + png, dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = testing::Slurp(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

// A close-up of the mouth has no face for the detector to find: every frame goes out lost,
// and the message says how to give the mouth's region instead. With it, nothing is lost.
TEST(Cli, TrackingACloseUpWithoutAFaceSuggestsTheRoi) {
  for (const char* program : {"/dvm-render", "/dvm-track"}) {
    if (!std::filesystem::exists(std::string(DVM_BIN_DIR) + program)) GTEST_SKIP();
  }
  testing::TempDir dir;
  const std::string video = dir.File("close-up.mp4");
  auto r = RunDvm("render --pinyin a1 --size 480x270 --mouth-width-px 160 -o " + video + " --truth " +
                      dir.File("truth.csv"),
                  dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunDvm("track " + video + " -o " + dir.File("lost.csv"), dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no mouth found on any frame"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--roi"), std::string::npos) << r.err;
  r = RunDvm("track " + video + " -o " + dir.File("found.csv") + " --roi 120,110,240,120", dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("no mouth found"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("lost"), std::string::npos) << r.err;
}

// libavfilter (the deinterlacer, with the 27 libraries Debian's brings) is loaded only
// when a video turns out to be interlaced: a progressive one is tracked without it.
TEST(Cli, TrackingLoadsTheDeinterlacerOnlyForInterlacedVideo) {
  for (const char* program : {"/dvm-render", "/dvm-track"}) {
    if (!std::filesystem::exists(std::string(DVM_BIN_DIR) + program)) GTEST_SKIP();
  }
  if (std::system("ffmpeg -version > /dev/null 2>&1") != 0) GTEST_SKIP() << "ffmpeg not installed";
  testing::TempDir dir;
  const std::string progressive = dir.File("progressive.mp4");
  const std::string interlaced = dir.File("interlaced.mp4");
  auto r = RunDvm("render --pinyin a1 --size 320x240 --mouth-width-px 60 -o " + progressive + " --truth " +
                      dir.File("truth.csv"),
                  dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string weave = "ffmpeg -nostdin -v error -y -i '" + progressive +
                            "' -vf tinterlace=mode=interleave_top -flags +ildct+ilme -c:v libx264 '" + interlaced + "'";
  ASSERT_EQ(std::system(weave.c_str()), 0) << weave;
  setenv("LD_DEBUG", "libs", 1);  // the dynamic loader names every library it loads on stderr
  const auto as_is = RunDvm("track " + progressive + " -o " + dir.File("p.csv"), dir.path().string());
  const auto woven = RunDvm("track " + interlaced + " -o " + dir.File("i.csv"), dir.path().string());
  unsetenv("LD_DEBUG");
  ASSERT_EQ(as_is.exit_code, 0) << as_is.err;
  ASSERT_EQ(woven.exit_code, 0) << woven.err;
  EXPECT_NE(as_is.err.find("libavcodec.so"), std::string::npos);  // the loader did speak
  EXPECT_EQ(as_is.err.find("libavfilter.so"), std::string::npos);
  EXPECT_NE(woven.err.find("libavfilter.so"), std::string::npos);
  EXPECT_NE(woven.err.find("deinterlaced (bwdif)"), std::string::npos);
}

}  // namespace
}  // namespace dvm
