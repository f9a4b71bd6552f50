#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "temp_dir.h"

namespace dvm::io {
namespace {

TEST(AtomicFile, WritesWholeContent) {
  testing::TempDir dir;
  WriteFileAtomically(dir.File("a.txt"), "hello\n");
  EXPECT_EQ(ReadFile(dir.File("a.txt")), "hello\n");
  WriteFileAtomically(dir.File("a.txt"), "second");
  EXPECT_EQ(ReadFile(dir.File("a.txt")), "second");
}

TEST(AtomicFile, AbandonedWriteLeavesTargetUntouchedAndNoTemporary) {
  testing::TempDir dir;
  WriteFileAtomically(dir.File("a.txt"), "original");
  {
    AtomicFile file(dir.File("a.txt"));
    file.stream() << "partial";
    // destroyed without Commit(), as when an exception unwinds mid-write
  }
  EXPECT_EQ(ReadFile(dir.File("a.txt")), "original");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, UnwritableTargetNamesTheFile) {
  try {
    WriteFileAtomically("/nonexistent-dir/x/out.csv", "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x/out.csv"), std::string::npos);
  }
}

TEST(AtomicFile, ReadingMissingFileOrDirectoryNamesIt) {
  testing::TempDir dir;
  EXPECT_THROW(ReadFile(dir.File("missing.json")), std::runtime_error);
  try {
    ReadFile(dir.path().string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos);
  }
}

}  // namespace
}  // namespace dvm::io
