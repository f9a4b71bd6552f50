#include "fit/recording.h"

#include <gtest/gtest.h>

namespace dvm::fit {
namespace {

io::Track SmallTrack() {
  io::Track t;
  t.parameters = {"width", "opening"};
  // Silence at 0–200 and 600–800 ms (width 50 px), speech between.
  for (int i = 0; i <= 20; ++i) {
    io::TrackFrame f;
    f.frame = i;
    f.time_ms = 40.0 * i;
    const bool speech = f.time_ms > 250 && f.time_ms < 550;
    f.values = {speech ? 40.0 : 50.0, speech ? 20.0 : 0.0};
    f.ok = i != 3;
    if (!f.ok) f.values = {5.0, 90.0};  // what a lost tracker might report
    t.frames.push_back(f);
  }
  return t;
}

const model::Timeline kTimeline{{}, {{250, 320, "b"}, {320, 550, "a"}}};

TEST(MakeRecording, DividesByTheNeutralWidthOfTheSilentFrames) {
  const Recording r = MakeRecording("r", SmallTrack(), kTimeline, {"opening", "width"});
  EXPECT_DOUBLE_EQ(r.mw0_px, 50.0);
  ASSERT_EQ(r.values_mw.size(), 2u);
  EXPECT_DOUBLE_EQ(r.values_mw[0][10], 0.4);  // opening at 400 ms: 20 px / 50
  EXPECT_DOUBLE_EQ(r.values_mw[1][10], 0.8);
  EXPECT_FALSE(r.ValidAt(0, 3));
  EXPECT_TRUE(r.ValidAt(0, 4));
  EXPECT_EQ(r.ValidCount(), 2 * 20);
}

TEST(MakeRecording, RejectsMissingColumnsLostTracksAndSpeechlessLabels) {
  EXPECT_THROW(MakeRecording("r", SmallTrack(), kTimeline, {"width", "upper"}), std::invalid_argument);
  io::Track lost = SmallTrack();
  for (auto& f : lost.frames) f.ok = false;
  EXPECT_THROW(MakeRecording("r", lost, kTimeline, {"width"}), std::invalid_argument);
  EXPECT_THROW(MakeRecording("r", SmallTrack(), model::Timeline{{}, {{0, 800, "sil"}}}, {"width"}),
               std::invalid_argument);
  io::Track backwards = SmallTrack();
  std::swap(backwards.frames[5].time_ms, backwards.frames[6].time_ms);
  EXPECT_THROW(MakeRecording("r", backwards, kTimeline, {"width"}), std::invalid_argument);
}

TEST(HasOnlyFinals, SeparatesStageOneFromStageTwoRecordings) {
  Recording r;
  r.timeline = {{}, {{0, 100, "sil"}, {100, 200, "a"}, {200, 260, "i"}}};
  EXPECT_TRUE(HasOnlyFinals(r));
  EXPECT_EQ(RecordingVisemes(r), (std::vector<std::string>{"a", "i"}));
  r.timeline.phones.push_back({300, 340, "b"});
  EXPECT_FALSE(HasOnlyFinals(r));
  r.timeline.phones = {{0, 100, "sil"}};
  EXPECT_FALSE(HasOnlyFinals(r));
}

}  // namespace
}  // namespace dvm::fit
