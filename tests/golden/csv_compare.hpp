#pragma once
// Field-by-field comparison of two CSV tables (header row + data rows), for the golden tests.
// Exact mode compares the text of every field (the writer prints doubles with 17 significant
// digits, so equal text is equal bits); tolerance mode parses numbers and accepts
// |a - b| <= abs_tol + rel_tol * max(|a|, |b|). Either way the first difference is reported
// with its row, column name and both values.
#include <string>
#include <vector>

namespace dodge::golden {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// Parses comma-separated text (no quoting: the golden CSVs hold numbers and plain words).
// False, with a message naming the line, when a row's field count differs from the header's.
bool parse_csv(const std::string& text, CsvTable& out, std::string& error);

struct Tolerance {
  bool exact = true;
  double abs_tol = 0.0;
  double rel_tol = 0.0;
};

struct CsvDifference {
  bool equal = true;
  long row = -1;            // 0-based data row (-1: header or row count)
  std::string column;       // column name
  std::string expected;     // both values as text
  std::string actual;
  std::string message;      // one line: "<table>: row 12 (frame=7), column px: expected 1.25, got 1.2500001"
};

// Compares `actual` against `expected`; `table` names the table in the message, and `key`
// names a column whose value is quoted in the message to locate the row (e.g. "frame").
CsvDifference compare_csv(const std::string& table, const CsvTable& expected,
                          const CsvTable& actual, const Tolerance& tolerance,
                          const std::string& key = "");

}  // namespace dodge::golden
