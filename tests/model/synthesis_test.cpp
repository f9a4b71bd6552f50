#include "model/synthesis.h"

#include <gtest/gtest.h>

#include "model/pinyin.h"
#include "test_model_builders.h"

namespace dvm::model {
namespace {

TEST(Synthesis, CurvesCoverEveryParameterOnTheGrid) {
  const VisemeModel m = DefaultModel();
  const Timeline t = LayOutSyllables(ParsePinyinList("ni3 hao3"), {});
  const auto times = RegularTimes(TimelineStartMs(t), TimelineEndMs(t), 10.0);
  const Curves c = Synthesize(m, t, times);
  ASSERT_EQ(c.parameters, m.parameters);
  ASSERT_EQ(c.values.size(), 4u);
  for (const auto& v : c.values) ASSERT_EQ(v.size(), times.size());
  // Rest at both ends, the a of hao opens the mouth well beyond the i of ni.
  const int opening = m.ParameterIndex("opening");
  EXPECT_NEAR(c.values[opening].front(), 0.0, 0.01);
  double max_ni = 0, max_hao = 0;
  for (size_t i = 0; i < times.size(); ++i) {
    const double v = c.values[opening][i];
    if (times[i] < t.syllables[0].end_ms) max_ni = std::max(max_ni, v);
    if (times[i] > t.syllables[1].start_ms) max_hao = std::max(max_hao, v);
  }
  EXPECT_GT(max_hao, 0.3);
  EXPECT_LT(max_ni, 0.15);
}

TEST(Synthesis, UnknownVisemeIsNamed) {
  const Timeline t{{}, {{0, 100, "a"}, {100, 200, "zz"}}};
  try {
    Synthesize(DefaultModel(), t, {50});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'zz'"), std::string::npos);
  }
}

TEST(Synthesis, RegularTimesIncludeTheEnd) {
  const auto t = RegularTimes(100, 200, 10);
  ASSERT_EQ(t.size(), 11u);
  EXPECT_DOUBLE_EQ(t.back(), 200);
  EXPECT_EQ(RegularTimes(0, 1000, 1000.0 / 30).size(), 31u);
  EXPECT_THROW(RegularTimes(0, 10, 0), std::invalid_argument);
}

TEST(Synthesis, DominanceTracesShareOneAtEveryTime) {
  const VisemeModel m = testing::HandModel();
  const Timeline t{{}, {{100, 160, "b"}, {160, 400, "a"}}};
  const auto times = RegularTimes(0, 600, 10);
  const auto traces = TraceDominance(m, t, "opening", times, 0.0);
  ASSERT_GE(traces.size(), 4u);  // b, a, leading and trailing silence
  for (size_t i = 0; i < times.size(); ++i) {
    double total = 0;
    for (const auto& tr : traces) total += tr.share[i];
    EXPECT_NEAR(total, 1.0, 1e-9) << times[i];
  }
}

}  // namespace
}  // namespace dvm::model
