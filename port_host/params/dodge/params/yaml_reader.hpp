#pragma once
// Strict reading of YAML maps for parameter and scenario files: every key a reader does not
// ask for is an error (a misspelt key must not silently fall back to its default), every
// value is checked for type and finiteness, and every error names the file, the line and the
// key path: "lab.yaml:12: walkers[1].speed_mps: expected a number, got 'fast'".
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace dodge::params {

class YamlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses `path`; throws YamlError "path: cannot open" or "path:line: <parser message>".
YAML::Node load_yaml_file(const std::string& path);

// A view of one YAML map. Reads record the keys they consumed; finish() rejects the rest.
class MapReader {
 public:
  // Throws if `node` is not a map (a null node is read as an empty map).
  MapReader(const YAML::Node& node, std::string file, std::string path);

  bool has(const std::string& key) const;

  double number(const std::string& key, double fallback);
  double number(const std::string& key);  // required
  // As number(key, fallback), but .inf and -.inf are numbers too (NaN is still an error).
  double extended_number(const std::string& key, double fallback);
  int integer(const std::string& key, int fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  std::string text(const std::string& key);
  Eigen::Vector3d vec3(const std::string& key);
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback);
  // As vec3(key, fallback), but with infinite components allowed.
  Eigen::Vector3d extended_vec3(const std::string& key, const Eigen::Vector3d& fallback);
  // A number or a 3-vector (a scalar means the same value on every axis).
  Eigen::Vector3d scalar_or_vec3(const std::string& key, const Eigen::Vector3d& fallback);
  std::vector<Eigen::Vector3d> vec3_list(const std::string& key);

  MapReader map(const std::string& key);            // required
  MapReader map_or_empty(const std::string& key);   // absent: an empty map
  // Each element of the sequence under `key` (absent: none), as a map.
  std::vector<MapReader> map_list(const std::string& key);

  // Marks `key` as belonging to another reader (e.g. dodge-onboard's `onboard:` section), so
  // finish() accepts it without this reader looking inside.
  void skip(const std::string& key) { read_.insert(key); }

  // Throws for keys that no read asked for, naming them and the keys that are allowed.
  void finish() const;

  // An error at this map (or at `key` in it, when given and present).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  // Checks used after a read: throw a YamlError naming the key unless the condition holds.
  void require(bool condition, const std::string& key, const std::string& message) const {
    if (!condition) fail(key, message);
  }

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  YAML::Node get(const std::string& key);
  std::string where(const YAML::Node& node) const;
  std::string key_path(const std::string& key) const;
  double to_number(const YAML::Node& node, const std::string& key, bool infinite_ok = false) const;
  Eigen::Vector3d to_vec3(const YAML::Node& node, const std::string& key, bool infinite_ok) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
};

}  // namespace dodge::params
