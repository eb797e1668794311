#pragma once
// A host tool's progress on stderr that stays readable where stderr goes: on a terminal one
// line redrawn in place ("\r"); in a log file a line per tenth of the work (and the last),
// so that `tail` of a campaign's log shows where it is and the file is not one long line.
//
//   ProgressLine progress;                       // decides once: isatty(stderr)
//   progress.update(done, total, text);          // text: the whole line, without "\r" or "\n"
#include <cstdio>
#include <string>

namespace dodge::port {

class ProgressLine {
 public:
  explicit ProgressLine(std::FILE* out = stderr);
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool terminal() const { return terminal_; }
  // Shows text for `done` of `total`; ends the line when done == total.
  void update(long done, long total, const std::string& text);

 private:
  std::FILE* out_;
  bool terminal_;
  long last_tenth_ = -1;  // the last tenth written to a log (-1: none yet)
};

}  // namespace dodge::port
