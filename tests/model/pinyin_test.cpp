#include "model/pinyin.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/mandarin_finals.h"

namespace dvm::model {
namespace {

std::vector<std::string> Visemes(const PinyinSyllable& s) {
  std::vector<std::string> out;
  if (!s.initial.empty()) out.push_back(s.initial);
  for (const auto& p : s.final_visemes) out.push_back(p.viseme);
  return out;
}

using V = std::vector<std::string>;

TEST(Pinyin, EveryLegalSyllableParsesInEveryTone) {
  const auto& legal = mandarin::LegalSyllables();
  EXPECT_GT(legal.size(), 395u);
  for (const std::string& s : legal) {
    for (const char* tone : {"", "1", "2", "3", "4", "5"}) {
      PinyinSyllable p;
      ASSERT_NO_THROW(p = ParsePinyin(s + tone)) << s << tone;
      double total = 0;
      for (const auto& part : p.final_visemes) {
        EXPECT_TRUE(IsKnownViseme(part.viseme)) << s;
        total += part.fraction;
      }
      EXPECT_NEAR(total, 1.0, 1e-12) << s;
      if (!p.initial.empty()) {
        EXPECT_TRUE(IsKnownViseme(p.initial)) << s;
      }
    }
  }
}

TEST(Pinyin, SplitsInitialAndFinal) {
  const auto s = ParsePinyin("zhuang1");
  EXPECT_EQ(s.initial, "zh");
  EXPECT_EQ(s.final_canonical, "uang");
  EXPECT_EQ(s.tone, 1);
  EXPECT_EQ(Visemes(s), (V{"zh", "u", "a", "g"}));
  EXPECT_EQ(Visemes(ParsePinyin("ba1")), (V{"b", "a"}));
  EXPECT_EQ(ParsePinyin("ba").tone, 5);
}

TEST(Pinyin, YAndWSpellingsAreZeroInitialGlides) {
  EXPECT_EQ(ParsePinyin("yi1").final_canonical, "i");
  EXPECT_EQ(ParsePinyin("ya1").final_canonical, "ia");
  EXPECT_EQ(ParsePinyin("you3").final_canonical, "iou");
  EXPECT_EQ(ParsePinyin("wu3").final_canonical, "u");
  EXPECT_EQ(ParsePinyin("wei4").final_canonical, "uei");
  EXPECT_EQ(ParsePinyin("yuan2").final_canonical, "üan");
  EXPECT_EQ(ParsePinyin("yong3").final_canonical, "iong");
  EXPECT_TRUE(ParsePinyin("yue4").initial.empty());
  EXPECT_EQ(Visemes(ParsePinyin("wo3")), (V{"u", "o"}));
}

TEST(Pinyin, UmlautSpellingsAgree) {
  for (const char* s : {"lü4", "lv4", "lu:4", "LÜ4"}) {
    const auto p = ParsePinyin(s);
    EXPECT_EQ(p.initial, "l") << s;
    EXPECT_EQ(p.final_canonical, "ü") << s;
    EXPECT_EQ(Visemes(p), (V{"l", "v"})) << s;
  }
  EXPECT_EQ(ParsePinyin("nüe4").final_canonical, "üe");
  EXPECT_EQ(ParsePinyin("lu4").final_canonical, "u");  // lu is not lü
}

TEST(Pinyin, PalatalsWithUMeanUmlaut) {
  EXPECT_EQ(ParsePinyin("ju2").final_canonical, "ü");
  EXPECT_EQ(ParsePinyin("que4").final_canonical, "üe");
  EXPECT_EQ(ParsePinyin("xuan3").final_canonical, "üan");
  EXPECT_EQ(ParsePinyin("jun1").final_canonical, "ün");
  EXPECT_THROW(ParsePinyin("jv1"), std::invalid_argument);  // written ju, not jv
}

TEST(Pinyin, ContractionsExpand) {
  EXPECT_EQ(ParsePinyin("liu2").final_canonical, "iou");
  EXPECT_EQ(ParsePinyin("gui4").final_canonical, "uei");
  EXPECT_EQ(ParsePinyin("lun2").final_canonical, "uen");
  EXPECT_EQ(Visemes(ParsePinyin("dui4")), (V{"d", "u", "e", "i"}));
}

TEST(Pinyin, ApicalVowelAndEr) {
  for (const char* s : {"zhi1", "chi1", "shi4", "ri4", "zi3", "ci2", "si4"}) {
    const auto p = ParsePinyin(s);
    EXPECT_EQ(p.final_canonical, "-i") << s;
    EXPECT_EQ(p.final_visemes.back().viseme, "ii") << s;
  }
  EXPECT_EQ(ParsePinyin("ji1").final_visemes.back().viseme, "i");  // not apical
  const auto er = ParsePinyin("er2");
  EXPECT_TRUE(er.initial.empty());
  EXPECT_EQ(Visemes(er), (V{"er"}));
}

TEST(Pinyin, IllegalSyllablesAreNamedInTheError) {
  for (const char* bad : {"bia1", "fi2", "xa1", "zhia", "ba6", "ba0", "b", "qong1", "1"}) {
    try {
      ParsePinyin(bad);
      FAIL() << bad << " parsed";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  try {
    ParsePinyin("huar1");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("erhua"), std::string::npos);
  }
}

TEST(Pinyin, LayOutSyllablesGivesTimedPhones) {
  SyllableTiming timing;
  timing.lead_ms = 100;
  timing.tail_ms = 100;
  timing.syllable_ms = 200;
  timing.pause_ms = 50;
  timing.initial_fraction = 0.25;
  const Timeline t = LayOutSyllables(ParsePinyinList("ba1 ai4"), timing);
  ASSERT_EQ(t.syllables.size(), 2u);
  EXPECT_DOUBLE_EQ(t.syllables[1].start_ms, 350);
  // sil, b, a, sil, a, i, sil
  ASSERT_EQ(t.phones.size(), 7u);
  EXPECT_EQ(t.phones[1].viseme, "b");
  EXPECT_DOUBLE_EQ(t.phones[1].end_ms, 150);
  EXPECT_DOUBLE_EQ(t.phones[4].start_ms, 350);  // zero-initial: the final starts at once
  EXPECT_DOUBLE_EQ(t.phones[4].end_ms, 350 + 0.6 * 200);
  EXPECT_DOUBLE_EQ(t.phones[6].end_ms, 650);
  EXPECT_NO_THROW(ValidateTimeline(t));
}

}  // namespace
}  // namespace dvm::model
