#pragma once
// Output files that appear complete or not at all: everything is written to "<path>.partial"
// and renamed to <path> by commit(). An AtomicFile destroyed without commit() removes its
// partial file, so an interrupted tool never leaves output that looks finished.
#include <fstream>
#include <string>

namespace dodge::port {

class AtomicFile {
 public:
  // Throws std::runtime_error "<path>: cannot create" when the directory is not writable.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  const std::string& path() const { return path_; }
  // Flushes, checks for write errors and renames into place. Throws on failure.
  void commit();

 private:
  std::string path_;
  std::string partial_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace dodge::port
