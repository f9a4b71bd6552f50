#include "pipeline/manifest.h"

#include <gtest/gtest.h>

namespace dvm::pipeline {
namespace {

TEST(Manifest, ReadsVideosAndReadyPairsRelativeToItsFolder) {
  const Manifest m = ParseManifest(
      "# a corpus\n"
      "\n"
      "final_a1.mp4\ta1\n"
      "takes/cv_ba1.mp4\tba1  ma1   # two syllables\n"
      "t/x.track.csv|t/x.TextGrid\tzhuang1\n"
      "/abs/y.truth.csv|y.txt\t\n",
      "corpus", "corpus/manifest.tsv");
  EXPECT_TRUE(m.problems.empty());
  ASSERT_EQ(m.entries.size(), 4u);
  EXPECT_EQ(m.entries[0].line, 3);
  EXPECT_EQ(m.entries[0].video_path, "corpus/final_a1.mp4");
  EXPECT_EQ(m.entries[0].name, "final_a1");
  EXPECT_FALSE(m.entries[0].ready_pair);
  EXPECT_EQ(m.entries[1].line, 4);
  EXPECT_EQ(m.entries[1].transcript, "ba1  ma1");
  ASSERT_EQ(m.entries[1].syllables.size(), 2u);
  EXPECT_EQ(m.entries[1].syllables[1].initial, "m");
  EXPECT_TRUE(m.entries[2].ready_pair);
  EXPECT_EQ(m.entries[2].track_path, "corpus/t/x.track.csv");
  EXPECT_EQ(m.entries[2].labels_path, "corpus/t/x.TextGrid");
  EXPECT_EQ(m.entries[2].name, "x");
  EXPECT_EQ(m.entries[3].track_path, "/abs/y.truth.csv");
  EXPECT_TRUE(m.entries[3].syllables.empty());  // a pair's transcript is optional
  EXPECT_EQ(m.entries[3].name, "y");
}

TEST(Manifest, EachMalformedLineIsAProblemWithItsLineAndTheRestGoOn) {
  const Manifest m = ParseManifest(
      "good.mp4\ta1\n"
      "no_tab.mp4 a1\n"
      "bad_pinyin.mp4\tba1 xyz3\n"
      "no_transcript.mp4\t\n"
      "\tba1\n"
      "x.csv|x.wav\ta1\n"
      "also_good.mp4\tlv4\n",
      "", "m.tsv");
  ASSERT_EQ(m.entries.size(), 2u);
  EXPECT_EQ(m.entries[0].line, 1);
  EXPECT_EQ(m.entries[1].line, 7);
  ASSERT_EQ(m.problems.size(), 5u);
  EXPECT_EQ(m.problems[0].line, 2);
  EXPECT_NE(m.problems[0].reason.find("tab"), std::string::npos);
  EXPECT_EQ(m.problems[1].line, 3);
  EXPECT_NE(m.problems[1].reason.find("illegal pinyin"), std::string::npos);
  EXPECT_NE(m.problems[1].reason.find("xyz3"), std::string::npos);
  EXPECT_EQ(m.problems[2].line, 4);
  EXPECT_NE(m.problems[2].reason.find("transcript"), std::string::npos);
  EXPECT_EQ(m.problems[3].line, 5);
  EXPECT_EQ(m.problems[4].line, 6);
  EXPECT_NE(m.problems[4].reason.find("x.wav"), std::string::npos);
  EXPECT_EQ(DescribeProblem("m.tsv", m.problems[1]), "m.tsv:3: bad_pinyin.mp4: " + m.problems[1].reason);
}

TEST(Manifest, RepeatedStemsGetDistinctNames) {
  const Manifest m = ParseManifest("a/t.mp4\ta1\nb/t.mp4\ta4\n", "", "m.tsv");
  ASSERT_EQ(m.entries.size(), 2u);
  EXPECT_NE(m.entries[0].name, m.entries[1].name);
}

}  // namespace
}  // namespace dvm::pipeline
