#pragma once
// Reads a numeric CSV (comma- or whitespace-separated; '#' starts a comment). A first line that
// does not parse as numbers is the header. Errors name the file and line:
// "poses.csv:7: field 3 'abc' is not a number".
#include <string>
#include <vector>

namespace dodge::port {

struct CsvTable {
  std::string path;
  std::vector<std::string> header;           // empty when the file has none
  std::vector<std::vector<double>> rows;
  std::vector<int> line_numbers;              // source line of each row, for messages

  // Index of a header column, or -1.
  int column(const std::string& name) const;
};

// Throws std::runtime_error on an unreadable file or a malformed number. NaN and inf parse
// (as "nan", "inf"): whether they are allowed is the caller's decision, which can then name
// the line.
CsvTable read_csv(const std::string& path);

}  // namespace dodge::port
