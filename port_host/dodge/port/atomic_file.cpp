#include "dodge/port/atomic_file.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

namespace dodge::port {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), partial_(path_ + ".partial"), out_(partial_) {
  if (!out_) throw std::runtime_error(path_ + ": cannot create file");
  // Full precision for doubles: logs are read back by tests and the report.
  out_.precision(17);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(partial_, ec);
}

void AtomicFile::commit() {
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  if (!good) throw std::runtime_error(path_ + ": write failed (disk full?)");
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);
  if (ec) throw std::runtime_error(path_ + ": cannot rename into place: " + ec.message());
  committed_ = true;
}

}  // namespace dodge::port
