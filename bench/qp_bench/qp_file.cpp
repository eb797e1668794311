#include "qp_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dodge::qp::file {
namespace {

// Line-oriented reader that skips comments and blank lines and remembers the line number.
class Lines {
 public:
  explicit Lines(std::istream& in) : in_(in) {}
  bool next(std::string& line) {
    while (std::getline(in_, line)) {
      ++number_;
      const auto first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      return true;
    }
    return false;
  }
  int number() const { return number_; }

 private:
  std::istream& in_;
  int number_ = 0;
};

bool parse_double(const std::string& token, double& v) {
  if (token.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(token.c_str(), &end);  // accepts inf, -inf
  return end != token.c_str() && *end == '\0' && errno != ERANGE;
}

bool parse_int(const std::string& token, int& v) {
  if (token.empty()) return false;
  char* end = nullptr;
  const long x = std::strtol(token.c_str(), &end, 10);
  if (*end != '\0' || x < 0 || x > 100000000) return false;
  v = static_cast<int>(x);
  return true;
}

}  // namespace

bool read_qp_file(const std::string& path, QpFile& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  Lines lines(in);
  out = QpFile{};
  auto fail = [&](const std::string& what) {
    error = path + ":" + std::to_string(lines.number()) + ": " + what;
    return false;
  };
  bool have_n = false, have_m = false, have_objective = false;
  bool have_p = false, have_q = false, have_c = false;
  bool have_l = false, have_u = false, have_lb = false, have_ub = false;
  std::string line;
  // count values, one per line, into v
  auto read_vector = [&](int count, std::vector<double>& v, const char* what) {
    v.resize(count);
    for (int i = 0; i < count; ++i) {
      if (!lines.next(line)) return fail(std::string("end of file inside ") + what);
      std::istringstream s(line);
      std::string token, extra;
      s >> token;
      if (!parse_double(token, v[i]) || (s >> extra)) return fail(std::string("bad value in ") + what);
    }
    return true;
  };
  auto read_triplets = [&](int count, int rows, std::vector<Triplet>& v, const char* what) {
    v.resize(count);
    for (int i = 0; i < count; ++i) {
      if (!lines.next(line)) return fail(std::string("end of file inside ") + what);
      std::istringstream s(line);
      std::string a, b, c, extra;
      s >> a >> b >> c;
      if (!parse_int(a, v[i].row) || !parse_int(b, v[i].col) || !parse_double(c, v[i].value) ||
          (s >> extra))
        return fail(std::string("bad entry in ") + what + " (expected: i j value)");
      if (v[i].row >= rows || v[i].col >= out.n) return fail(std::string("index out of range in ") + what);
      if (!std::isfinite(v[i].value)) return fail(std::string("non-finite value in ") + what);
    }
    return true;
  };
  while (lines.next(line)) {
    std::istringstream s(line);
    std::string key, value, extra;
    s >> key;
    s >> value;
    if (s >> extra) return fail("unexpected text after '" + key + " " + value + "'");
    const bool sized = have_n && have_m;
    if (key == "name") {
      out.name = value;
    } else if (key == "status") {
      out.status = value;
    } else if (key == "n") {
      if (!parse_int(value, out.n) || out.n < 1) return fail("bad n");
      have_n = true;
    } else if (key == "m") {
      if (!parse_int(value, out.m)) return fail("bad m");
      have_m = true;
    } else if (key == "r") {
      if (!parse_double(value, out.r) || !std::isfinite(out.r)) return fail("bad r");
    } else if (key == "objective") {
      if (!parse_double(value, out.objective) || !std::isfinite(out.objective)) return fail("bad objective");
      have_objective = true;
    } else if (!sized) {
      return fail("section '" + key + "' before n and m");
    } else if (key == "P" || key == "C") {
      int count = 0;
      if (!parse_int(value, count)) return fail("bad entry count for " + key);
      if (key == "P") {
        if (!read_triplets(count, out.n, out.P, "P")) return false;
        for (const Triplet& t : out.P)
          if (t.row > t.col) return fail("P entry below the diagonal (the format stores the upper triangle)");
        have_p = true;
      } else {
        if (!read_triplets(count, out.m, out.C, "C")) return false;
        have_c = true;
      }
    } else if (key == "q") {
      if (!value.empty()) return fail("'q' takes no count");
      if (!read_vector(out.n, out.q, "q")) return false;
      have_q = true;
    } else if (key == "l" || key == "u") {
      if (!value.empty()) return fail("'" + key + "' takes no count");
      if (!read_vector(out.m, key == "l" ? out.l : out.u, key.c_str())) return false;
      (key == "l" ? have_l : have_u) = true;
    } else if (key == "lb" || key == "ub") {
      if (!value.empty()) return fail("'" + key + "' takes no count");
      if (!read_vector(out.n, key == "lb" ? out.lb : out.ub, key.c_str())) return false;
      (key == "lb" ? have_lb : have_ub) = true;
    } else {
      return fail("unknown section '" + key + "'");
    }
  }
  if (!have_n || !have_m) return fail("missing n or m");
  if (!have_objective) return fail("missing objective");
  if (!have_p || !have_q) return fail("missing P or q");
  if (!have_lb || !have_ub) return fail("missing lb or ub");
  if (out.m > 0 && (!have_c || !have_l || !have_u)) return fail("missing C, l or u");
  if (out.m == 0) out.l.clear(), out.u.clear();
  return true;
}

}  // namespace dodge::qp::file
