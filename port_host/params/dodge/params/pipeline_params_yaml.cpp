#include "dodge/params/pipeline_params_yaml.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dodge/params/param_text.hpp"
#include "dodge/params/yaml_reader.hpp"

namespace dodge::params {
namespace {

// The visitors of the parameter tables (core/dodge/param/table.hpp): reading and writing walk
// the same rows, so they can never disagree about names, and the reader checks each value
// against its declared range where it stands in the file.
class Reader {
 public:
  explicit Reader(MapReader r) : r_(std::move(r)) {}
  template <class T>
  void number(const char* key, T& x, const char*, param::Lower lo, param::Upper hi, const char*) {
    if (!r_.has(key)) return read_absent(key);
    x = read(key, x, admits_infinity(lo, hi));
    r_.require(param::in_range(x, lo, hi), key,
               "expected a value in " + range_text(lo, hi) + ", got " + plain_value(x));
  }
  template <class T>
  void derived(const char* key, T&, const char*, param::Lower, param::Upper, const char* source,
               const char*) {
    if (r_.has(key)) r_.fail(key, std::string("is set from ") + source + ": set it there");
  }
  void flag(const char* key, bool& x, const char*) { x = r_.boolean(key, x); }
  template <class E, std::size_t N>
  void choice(const char* key, E& x, const param::EnumName<E> (&names)[N], const char*) {
    std::string current;
    for (const auto& n : names)
      if (n.value == x) current = n.name;
    const std::string given = r_.text(key, current);
    std::string allowed;
    for (const auto& n : names) {
      if (given == n.name) {
        x = n.value;
        return;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(n.name);
    }
    r_.fail(key, "expected one of " + allowed + ", got '" + given + "'");
  }
  template <class S> void section(const char* key, S& s, const char*) {
    Reader sub(r_.map_or_empty(key));
    visit_params(sub, s);
    sub.r_.finish();
  }
  MapReader& map() { return r_; }

 private:
  void read_absent(const char* key) { r_.skip(key); }
  double read(const char* key, double x, bool infinite_ok) {
    return infinite_ok ? r_.extended_number(key, x) : r_.number(key, x);
  }
  int read(const char* key, int x, bool) { return r_.integer(key, x); }
  Vec3 read(const char* key, const Vec3& x, bool infinite_ok) {
    return infinite_ok ? r_.extended_vec3(key, x) : r_.vec3(key, x);
  }
  MapReader r_;
};

class Writer {
 public:
  Writer(std::ostream& out, int indent) : out_(out), pad_(static_cast<std::size_t>(indent), ' ') {}
  void number(const char* key, double x, const char*, param::Lower, param::Upper, const char*) {
    out_ << pad_ << key << ": " << yaml_number(x) << "\n";
  }
  void number(const char* key, int x, const char*, param::Lower, param::Upper, const char*) {
    out_ << pad_ << key << ": " << x << "\n";
  }
  void number(const char* key, const Vec3& x, const char*, param::Lower, param::Upper,
              const char*) {
    out_ << pad_ << key << ": [" << yaml_number(x.x()) << ", " << yaml_number(x.y()) << ", "
         << yaml_number(x.z()) << "]\n";
  }
  template <class T>
  void derived(const char*, const T&, const char*, param::Lower, param::Upper, const char*,
               const char*) {}
  void flag(const char* key, bool x, const char*) {
    out_ << pad_ << key << ": " << (x ? "true" : "false") << "\n";
  }
  template <class E, std::size_t N>
  void choice(const char* key, E x, const param::EnumName<E> (&names)[N], const char*) {
    for (const auto& n : names)
      if (n.value == x) out_ << pad_ << key << ": " << n.name << "\n";
  }
  template <class S> void section(const char* key, const S& s, const char*) {
    out_ << pad_ << key << ":\n";
    Writer sub(out_, static_cast<int>(pad_.size()) + 2);
    visit_params(sub, s);
  }

 private:
  std::ostream& out_;
  std::string pad_;
};

void check(Status status, const MapReader& root, const char* section) {
  if (!ok(status))
    root.fail(section, std::string("rejected by the component's validate() (") + to_string(status) +
                           "): its values are in range but do not fit together (docs/parameters.md)");
}

}  // namespace

PipelineParams read_pipeline_params(const std::string& path,
                                    const std::vector<std::string>& other_sections) {
  Reader root(MapReader(load_yaml_file(path), path, ""));
  for (const std::string& key : other_sections) root.map().skip(key);
  PipelineParams p;
  visit_params(root, p);
  root.map().finish();
  check(validate(p.camera), root.map(), "camera");
  const PipelineParams derived = with_sensor(p);
  check(validate(derived.detector), root.map(), "detector");
  check(validate(derived.tracker), root.map(), "tracker");
  check(validate(derived.map), root.map(), "map");
  check(validate(derived.route), root.map(), "route");
  check(plan::validate(derived.mpc), root.map(), "mpc");
  return p;
}

void write_pipeline_params(const std::string& path, const PipelineParams& p) {
  std::ostringstream text;
  text << "# dodge pipeline parameters: every parameter of PipelineParams; absent keys take the\n"
          "# defaults, units and ranges of docs/parameters.md\n";
  Writer w(text, 0);
  visit_params(w, p);
  // Written under a temporary name and renamed: never a half-written parameters file.
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << text.str();
    if (!out.flush()) throw std::runtime_error(path + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw std::runtime_error(path + ": cannot rename into place: " + ec.message());
}

}  // namespace dodge::params
