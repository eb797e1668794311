#include "dodge/port/progress_line.hpp"

#include <unistd.h>

namespace dodge::port {

ProgressLine::ProgressLine(std::FILE* out) : out_(out), terminal_(isatty(fileno(out)) == 1) {}

void ProgressLine::update(long done, long total, const std::string& text) {
  const bool last = done >= total;
  if (terminal_) {
    std::fprintf(out_, "\r%s", text.c_str());
    if (last) std::fputc('\n', out_);
  } else {
    const long tenth = total > 0 ? done * 10 / total : 10;
    if (tenth == last_tenth_ && !last) return;
    if (last && last_tenth_ == 10) return;  // the end already written
    last_tenth_ = tenth;
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
}

}  // namespace dodge::port
