#include "dodge/params/pipeline_params_yaml.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dodge/params/param_text.hpp"
#include "dodge/params/table_reader.hpp"
#include "dodge/params/yaml_reader.hpp"

namespace dodge::params {
namespace {

// The writer walks the same rows as the reader (table_reader.hpp), so the two can never
// disagree about names.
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
  TableReader root(MapReader(load_yaml_file(path), path, ""));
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
