// ProgressLine into a file (not a terminal): one line per tenth of the work and the last, no
// carriage returns, so a campaign's log stays readable.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "dodge/port/progress_line.hpp"

using dodge::port::ProgressLine;

namespace {
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s.push_back(static_cast<char>(c));
  return s;
}
}  // namespace

TEST_CASE("progress into a log file: a line per tenth and the last, no carriage return", "[unit]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  {
    ProgressLine progress(f);
    CHECK_FALSE(progress.terminal());
    for (long i = 0; i <= 1000; ++i) progress.update(i, 1000, "step " + std::to_string(i));
    progress.update(1000, 1000, "step 1000 again");  // the end is written once
  }
  const std::string log = contents(f);
  std::fclose(f);
  CHECK(log.find('\r') == std::string::npos);
  int lines = 0;
  for (char c : log) lines += c == '\n';
  CHECK(lines == 11);  // tenths 0 .. 10
  CHECK(log.rfind("step 1000\n") != std::string::npos);
  CHECK(log.find("step 100\n") != std::string::npos);
  CHECK(log.find("again") == std::string::npos);
}
