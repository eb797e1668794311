#include "dodge/port/csv_reader.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dodge::port {
namespace {

// Comma-separated when the line has a comma (each field trimmed; empty fields kept, so they
// are reported rather than shifting the columns), else whitespace-separated (TUM's files).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  const bool commas = line.find(',') != std::string::npos;
  std::istringstream in(line);
  std::string field;
  if (commas) {
    while (std::getline(in, field, ',')) {
      const auto first = field.find_first_not_of(" \t\r");
      const auto last = field.find_last_not_of(" \t\r");
      out.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
    }
    if (!line.empty() && line.back() == ',') out.push_back("");
  } else {
    while (in >> field) out.push_back(field);
  }
  return out;
}

bool parse_number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  CsvTable t;
  t.path = path;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const std::vector<std::string> fields = split(line);
    if (fields.empty() || (fields.size() == 1 && fields[0].empty())) continue;
    std::vector<double> row(fields.size());
    bool numeric = true;
    std::size_t bad = 0;
    for (std::size_t i = 0; i < fields.size() && numeric; ++i)
      if (!parse_number(fields[i], row[i])) numeric = false, bad = i;
    if (!numeric) {
      if (t.rows.empty() && t.header.empty()) {
        t.header = fields;
        continue;
      }
      throw std::runtime_error(path + ":" + std::to_string(number) + ": field " +
                               std::to_string(bad + 1) + " '" + fields[bad] +
                               "' is not a number");
    }
    t.rows.push_back(std::move(row));
    t.line_numbers.push_back(number);
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return t;
}

}  // namespace dodge::port
