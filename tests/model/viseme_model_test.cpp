#include "model/viseme_model.h"

#include <gtest/gtest.h>

#include "model/pinyin.h"

namespace dvm::model {
namespace {

std::string Why(const VisemeModel& m) {
  std::string why;
  EXPECT_FALSE(m.IsValid(&why));
  return why;
}

TEST(VisemeModel, DefaultModelIsValidAndCoversTheInventory) {
  const VisemeModel m = DefaultModel();
  std::string why;
  EXPECT_TRUE(m.IsValid(&why)) << why;
  for (const auto& v : InitialVisemes()) EXPECT_EQ(m.visemes.count(v), 1u) << v;
  for (const auto& v : FinalVisemes()) EXPECT_EQ(m.visemes.count(v), 1u) << v;
  ASSERT_NE(m.FindClosure("m", "opening"), nullptr);
  EXPECT_EQ(m.FindClosure("a", "opening"), nullptr);
}

TEST(VisemeModel, InvalidModelsSayWhichKey) {
  VisemeModel m = DefaultModel();
  m.silence.erase("upper");
  EXPECT_EQ(Why(m), "silence.upper: missing");

  m = DefaultModel();
  m.visemes["a"].parameters["width"].alpha = 0;
  EXPECT_EQ(Why(m), "visemes.a.width.alpha: must be positive");

  m = DefaultModel();
  m.visemes["o"].parameters["lower"].theta_after = -1;
  EXPECT_EQ(Why(m), "visemes.o.lower.theta_after: must be positive");

  m = DefaultModel();
  m.visemes["e"].parameters.erase("opening");
  EXPECT_EQ(Why(m), "visemes.e.opening: missing");

  m = DefaultModel();
  m.closure.push_back({"bb", "opening", 30, 40});
  EXPECT_EQ(Why(m), "closure[3].viseme: unknown viseme 'bb'");

  m = DefaultModel();
  m.closure[0].window_ms = 0;
  EXPECT_EQ(Why(m), "closure[0].window_ms: must be positive");

  m = DefaultModel();
  m.exponent_c = 0;
  EXPECT_EQ(Why(m), "exponent_c: must be a positive number");
}

}  // namespace
}  // namespace dvm::model
