#pragma once
// A CSV log with a header row, written atomically (see atomic_file.hpp). Numbers are written
// with full double precision so a log read back is bit-identical to what was logged.
#include <initializer_list>
#include <string>
#include <vector>

#include "dodge/port/atomic_file.hpp"

namespace dodge::port {

class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& columns);

  // One row; the number of fields must equal the number of columns (else std::logic_error).
  void row(std::initializer_list<double> values);
  void row(const std::vector<double>& values);
  // Rows mixing text and numbers: fields already formatted.
  void row_text(const std::vector<std::string>& fields);
  std::size_t rows() const { return rows_; }
  void commit() { file_.commit(); }

 private:
  AtomicFile file_;
  std::size_t columns_;
  std::size_t rows_ = 0;
};

// A double as the shortest text that reads back to the same value ("nan" for NaN).
std::string format_number(double v);

}  // namespace dodge::port
