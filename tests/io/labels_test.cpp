#include "io/labels.h"

#include <gtest/gtest.h>

#include "temp_dir.h"

namespace dvm::io {
namespace {

model::Timeline Sample() {
  model::Timeline t;
  t.syllables = {{200, 450, "ba1"}, {700, 950, "lü4"}};
  t.phones = {{0, 200, "sil"}, {200, 275, "b"}, {275, 450, "a"}, {450, 700, "sil"},
              {700, 775, "l"}, {775, 950, "v"}, {950, 1200, "sil"}};
  return t;
}

void ExpectSameTimeline(const model::Timeline& a, const model::Timeline& b) {
  ASSERT_EQ(a.phones.size(), b.phones.size());
  for (size_t i = 0; i < a.phones.size(); ++i) {
    EXPECT_NEAR(a.phones[i].start_ms, b.phones[i].start_ms, 1e-9);
    EXPECT_NEAR(a.phones[i].end_ms, b.phones[i].end_ms, 1e-9);
    EXPECT_EQ(a.phones[i].viseme, b.phones[i].viseme);
  }
  ASSERT_EQ(a.syllables.size(), b.syllables.size());
  for (size_t i = 0; i < a.syllables.size(); ++i) {
    EXPECT_EQ(a.syllables[i].pinyin, b.syllables[i].pinyin);
    EXPECT_NEAR(a.syllables[i].end_ms, b.syllables[i].end_ms, 1e-9);
  }
}

TEST(Labels, TextGridRoundTripsBothTiers) {
  testing::TempDir dir;
  WriteLabels(dir.File("a.TextGrid"), Sample());
  ExpectSameTimeline(ReadLabels(dir.File("a.TextGrid")), Sample());
}

TEST(Labels, AudacityRoundTripsPhonesAndSyllables) {
  testing::TempDir dir;
  WriteLabels(dir.File("a.txt"), Sample());
  ExpectSameTimeline(ReadLabels(dir.File("a.txt")), Sample());
}

TEST(Labels, ReadsPraatShortTextFormatToo) {
  const std::string text =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n1\n<exists>\n1\n"
      "\"IntervalTier\"\n\"phones\"\n0\n1\n3\n0\n0.2\n\"\"\n0.2\n0.6\n\"a\"\n0.6\n1\n\"\"\n";
  const model::Timeline t = ParseTextGrid(text, "s.TextGrid");
  ASSERT_EQ(t.phones.size(), 3u);
  EXPECT_EQ(t.phones[1].viseme, "a");
  EXPECT_DOUBLE_EQ(t.phones[1].end_ms, 600);
  EXPECT_EQ(t.phones[0].viseme, "sil");
}

TEST(Labels, MalformedTextGridNamesFileAndLine) {
  std::string text = FormatTextGrid(Sample());
  const size_t at = text.find("xmax = 0.275");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 12, "xmax = 0.2x5");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  try {
    ParseTextGrid(text, "bad.TextGrid");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "bad.TextGrid:" + std::to_string(line) + ": '0.2x5' is not a number");
  }
  EXPECT_THROW(ParseTextGrid("File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n0 1 <exists> 1\n",
                             "cut.TextGrid"),
               std::invalid_argument);
  EXPECT_THROW(ParseTextGrid("hello", "x.TextGrid"), std::invalid_argument);
}

TEST(Labels, MalformedAudacityNamesFileAndLine) {
  try {
    ParseAudacityLabels("0.1\t0.2\ta\n0.3\tzz\tb\n", "l.txt");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "l.txt:2: 'zz' is not a time in seconds");
  }
  EXPECT_THROW(ParseAudacityLabels("0.5\t0.4\ta\n", "l.txt"), std::invalid_argument);
  EXPECT_THROW(ParseAudacityLabels("0.5\t0.5\ta\n", "l.txt"), std::invalid_argument);
  EXPECT_THROW(ParseAudacityLabels("", "l.txt"), std::invalid_argument);
  // Audacity's spectral-selection lines are skipped.
  EXPECT_EQ(ParseAudacityLabels("0.1\t0.2\ta\n\\\t100\t2000\n", "l.txt").phones.size(), 1u);
}

TEST(Labels, FormatChosenByExtension) {
  EXPECT_EQ(LabelFormatForPath("x.TextGrid"), LabelFormat::kTextGrid);
  EXPECT_EQ(LabelFormatForPath("x.textgrid"), LabelFormat::kTextGrid);
  EXPECT_EQ(LabelFormatForPath("x.tsv"), LabelFormat::kAudacity);
  EXPECT_THROW(LabelFormatForPath("x.lab"), std::invalid_argument);
}

}  // namespace
}  // namespace dvm::io
