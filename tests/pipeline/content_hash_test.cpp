#include "pipeline/content_hash.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../io/temp_dir.h"

namespace dvm::pipeline {
namespace {

TEST(Sha256, MatchesTheStandardTestVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  Sha256 million;
  const std::string chunk(1000, 'a');
  for (int i = 0; i < 1000; ++i) million.Update(chunk);
  EXPECT_EQ(million.HexDigest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, OfFileEqualsOfItsBytesAndNamesAMissingFile) {
  testing::TempDir dir;
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes += static_cast<char>(i * 7919 % 256);
  std::ofstream(dir.File("blob.bin"), std::ios::binary) << bytes;
  EXPECT_EQ(Sha256OfFile(dir.File("blob.bin")), Sha256Hex(bytes));
  try {
    Sha256OfFile(dir.File("missing.mp4"));
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.mp4"), std::string::npos);
  }
}

}  // namespace
}  // namespace dvm::pipeline
