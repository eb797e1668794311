#pragma once
// Minimal "--key value" / "--flag" command-line parsing for the harness programs: unknown
// options and missing values are errors with a one-line message.
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace dodge::harness {

class CliArgs {
 public:
  // `with_value`: options that take a value; `flags`: options that do not.
  CliArgs(int argc, char** argv, const std::set<std::string>& with_value,
          const std::set<std::string>& flags) {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (flags.count(a)) {
        values_[a] = "1";
      } else if (with_value.count(a)) {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        values_[a] = argv[++i];
      } else {
        throw std::invalid_argument("unknown argument '" + a + "'");
      }
    }
  }
  bool has(const std::string& k) const { return values_.count(k) > 0; }
  std::string text(const std::string& k, const std::string& fallback = "") const {
    return has(k) ? values_.at(k) : fallback;
  }
  long long integer(const std::string& k, long long fallback) const {
    if (!has(k)) return fallback;
    const std::string& v = values_.at(k);
    char* end = nullptr;
    const long long n = std::strtoll(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0') throw std::invalid_argument(k + ": '" + v + "' is not an integer");
    return n;
  }

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace dodge::harness
