#pragma once
// SHA-256 of bytes and files, as lowercase hex: the content addresses of the recording
// cache (recording_cache.h).
//
//   dvm::pipeline::Sha256 h;
//   h.Update("abc");
//   std::string hex = h.HexDigest();        // "ba7816bf…"
//   std::string file = dvm::pipeline::Sha256OfFile("take1.mp4");

#include <array>
#include <cstdint>
#include <string>

namespace dvm::pipeline {

class Sha256 {
 public:
  Sha256();
  void Update(const void* data, size_t size);
  void Update(const std::string& text) { Update(text.data(), text.size()); }
  // Finishes the hash; the object must not be updated afterwards.
  std::string HexDigest();

 private:
  void Block(const uint8_t* block);
  std::array<uint32_t, 8> state_;
  std::array<uint8_t, 64> buffer_{};
  size_t buffered_ = 0;
  uint64_t length_bytes_ = 0;
};

std::string Sha256Hex(const std::string& bytes);

// Streams the file; throws std::runtime_error naming it when it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace dvm::pipeline
