#include "io/curve_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "temp_dir.h"

namespace dvm::io {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseTrack(text, "t.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CurveCsv, RoundTripsDoublesExactly) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  model::Curves curves;
  curves.parameters = {"width", "opening"};
  curves.values.resize(2);
  for (int i = 0; i < 50; ++i) {
    curves.times_ms.push_back(i * 10.0 / 3.0);
    curves.values[0].push_back(u(rng));
    curves.values[1].push_back(u(rng) * 1e-7);
  }
  testing::TempDir dir;
  WriteCurves(dir.File("c.csv"), curves);
  const model::Curves back = ReadCurves(dir.File("c.csv"));
  ASSERT_EQ(back.parameters, curves.parameters);
  ASSERT_EQ(back.times_ms, curves.times_ms);
  EXPECT_EQ(back.values, curves.values);
}

TEST(CurveCsv, FormatsNumbersShortestExact) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(FormatNumber(250), "250");
  EXPECT_EQ(FormatNumber(NAN), "nan");
}

TEST(CurveCsv, MalformedCurvesNameTheLine) {
  try {
    ParseCurves("time_ms,width\n0,1\n10,abc\n", "c.csv");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "c.csv:3: column 'width': 'abc' is not a number");
  }
  EXPECT_THROW(ParseCurves("t,width\n0,1\n", "c.csv"), std::invalid_argument);
  EXPECT_THROW(ParseCurves("time_ms,width\n10,1\n0,1\n", "c.csv"), std::invalid_argument);
  EXPECT_THROW(ParseCurves("", "c.csv"), std::invalid_argument);
}

TEST(TrackCsv, RoundTripsWithStatusAndExtras) {
  Track track;
  track.parameters = {"width", "opening", "upper", "lower"};
  track.extra_columns = {"centre_x_px", "centre_y_px", "angle_deg"};
  for (int i = 0; i < 5; ++i) {
    TrackFrame f;
    f.frame = i;
    f.time_ms = 40.0 * i;
    f.values = {120.5 + i, 3.25, 14.0, 18.0};
    f.extra = {320.0, 240.5, -1.5};
    f.confidence = 0.9;
    f.ok = i != 3;
    track.frames.push_back(f);
  }
  const Track back = ParseTrack(FormatTrack(track), "t.csv");
  ASSERT_EQ(back.frames.size(), 5u);
  EXPECT_EQ(back.parameters, track.parameters);
  EXPECT_EQ(back.extra_columns, track.extra_columns);
  EXPECT_FALSE(back.frames[3].ok);
  EXPECT_DOUBLE_EQ(back.frames[4].values[0], 124.5);
  EXPECT_DOUBLE_EQ(back.frames[2].extra[1], 240.5);
}

TEST(TrackCsv, MalformedTracksNameTheLine) {
  const std::string header = "frame,time_ms,width,opening,confidence,status\n";
  EXPECT_EQ(ErrorOf(header + "0,0,100,2,0.9,ok\n1,40,100,2,0.9,maybe\n"),
            "t.csv:3: status must be 'ok' or 'lost', not 'maybe'");
  EXPECT_EQ(ErrorOf(header + "0,0,100,2,1.5,ok\n"), "t.csv:2: confidence must lie in 0..1");
  EXPECT_EQ(ErrorOf(header + "0,0,100,2,0.9\n"), "t.csv:2: expected 6 columns, found 5");
  EXPECT_EQ(ErrorOf("frame,time_ms,width,confidence\n"), "t.csv:1: missing column 'status'");
  EXPECT_EQ(ErrorOf(header + "0,0,nan,2,0.9,ok\n"),
            "t.csv:2: column 'width' must be finite on an ok frame");
  EXPECT_EQ(ErrorOf(header + "0,0,nan,nan,0,lost\n"), "");  // lost frames may be empty
}

}  // namespace
}  // namespace dvm::io
