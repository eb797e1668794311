#include "dodge/port/csv_writer.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace dodge::port {

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns)
    : file_(path), columns_(columns.size()) {
  for (std::size_t i = 0; i < columns.size(); ++i)
    file_.stream() << (i ? "," : "") << columns[i];
  file_.stream() << '\n';
}

void CsvWriter::row(std::initializer_list<double> values) {
  row(std::vector<double>(values));
}

void CsvWriter::row(const std::vector<double>& values) {
  if (values.size() != columns_)
    throw std::logic_error(file_.path() + ": row has " + std::to_string(values.size()) +
                           " fields, header has " + std::to_string(columns_));
  std::string line;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) line += ',';
    line += format_number(values[i]);
  }
  file_.stream() << line << '\n';
  ++rows_;
}

void CsvWriter::row_text(const std::vector<std::string>& fields) {
  if (fields.size() != columns_)
    throw std::logic_error(file_.path() + ": row has " + std::to_string(fields.size()) +
                           " fields, header has " + std::to_string(columns_));
  for (std::size_t i = 0; i < fields.size(); ++i) file_.stream() << (i ? "," : "") << fields[i];
  file_.stream() << '\n';
  ++rows_;
}

}  // namespace dodge::port
