#include "golden/csv_compare.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace dodge::golden {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size();
}

bool fields_match(const std::string& a, const std::string& b, const Tolerance& tol) {
  if (a == b) return true;
  if (tol.exact) return false;
  double x = 0.0, y = 0.0;
  if (!parse_number(a, x) || !parse_number(b, y)) return false;  // words must match exactly
  if (std::isnan(x) || std::isnan(y)) return std::isnan(x) && std::isnan(y);
  return std::fabs(x - y) <= tol.abs_tol + tol.rel_tol * std::fmax(std::fabs(x), std::fabs(y));
}

}  // namespace

bool parse_csv(const std::string& text, CsvTable& out, std::string& error) {
  out = CsvTable{};
  std::istringstream in(text);
  std::string line;
  long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> fields = split_fields(line);
    if (out.header.empty()) {
      out.header = std::move(fields);
      continue;
    }
    if (fields.size() != out.header.size()) {
      error = "line " + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
              " fields, header has " + std::to_string(out.header.size());
      return false;
    }
    out.rows.push_back(std::move(fields));
  }
  if (out.header.empty()) {
    error = "no header row";
    return false;
  }
  return true;
}

CsvDifference compare_csv(const std::string& table, const CsvTable& expected,
                          const CsvTable& actual, const Tolerance& tolerance,
                          const std::string& key) {
  CsvDifference d;
  auto fail = [&](long row, const std::string& column, const std::string& e, const std::string& a,
                  const std::string& where) {
    d.equal = false;
    d.row = row;
    d.column = column;
    d.expected = e;
    d.actual = a;
    d.message = table + ": " + where + ": expected " + e + ", got " + a;
    return d;
  };
  if (expected.header != actual.header) {
    for (std::size_t c = 0; c < std::max(expected.header.size(), actual.header.size()); ++c) {
      const std::string e = c < expected.header.size() ? expected.header[c] : "(none)";
      const std::string a = c < actual.header.size() ? actual.header[c] : "(none)";
      if (e != a) return fail(-1, e, e, a, "header column " + std::to_string(c + 1));
    }
  }
  int key_column = -1;
  for (std::size_t c = 0; c < expected.header.size(); ++c)
    if (!key.empty() && expected.header[c] == key) key_column = static_cast<int>(c);

  const std::size_t common = std::min(expected.rows.size(), actual.rows.size());
  for (std::size_t r = 0; r < common; ++r) {
    for (std::size_t c = 0; c < expected.header.size(); ++c) {
      const std::string& e = expected.rows[r][c];
      const std::string& a = actual.rows[r][c];
      if (fields_match(e, a, tolerance)) continue;
      std::string where = "row " + std::to_string(r + 1);
      if (key_column >= 0) where += " (" + key + "=" + expected.rows[r][key_column] + ")";
      where += ", column " + expected.header[c];
      return fail(static_cast<long>(r), expected.header[c], e, a, where);
    }
  }
  if (expected.rows.size() != actual.rows.size())
    return fail(-1, "", std::to_string(expected.rows.size()) + " rows",
                std::to_string(actual.rows.size()) + " rows", "row count");
  return d;
}

}  // namespace dodge::golden
