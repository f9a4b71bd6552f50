#pragma once
// Writes a file whole or not at all: the content goes to a temporary file beside the
// target, is flushed to disk and renamed over the target. A failure leaves the target as
// it was and removes the temporary.
//
//   dvm::io::WriteFileAtomically("out.csv", text);          // throws std::runtime_error
//   dvm::io::AtomicFile f("out.bin");  f.stream() << ...;  f.Commit();

#include <fstream>
#include <string>

namespace dvm::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // removes the temporary unless Commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& temporary_path() const { return temp_path_; }
  void Commit();  // throws std::runtime_error naming the target

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

void WriteFileAtomically(const std::string& path, const std::string& content);

// Reads a whole file; throws std::runtime_error naming it when it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace dvm::io
