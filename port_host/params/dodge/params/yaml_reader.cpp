#include "dodge/params/yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

namespace dodge::params {

YAML::Node load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw YamlError(path + ": cannot open file");
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw YamlError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

namespace {
// An absent (undefined) or empty node reads as an empty map. Assigning to an undefined node
// would throw, so the choice is made before node_ is constructed.
YAML::Node map_or_empty_node(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return YAML::Node(YAML::NodeType::Map);
  return node;
}
}  // namespace

MapReader::MapReader(const YAML::Node& node, std::string file, std::string path)
    : node_(map_or_empty_node(node)), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap())
    throw YamlError(where(node_) + (path_.empty() ? std::string("document") : path_) +
                    ": expected a map of keys");
}

std::string MapReader::where(const YAML::Node& node) const {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return file_ + ": ";
  return file_ + ":" + std::to_string(mark.line + 1) + ": ";
}

std::string MapReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void MapReader::fail(const std::string& key, const std::string& message) const {
  if (!key.empty() && node_[key]) throw YamlError(where(node_[key]) + key_path(key) + ": " + message);
  const std::string label = key.empty() ? path_ : key_path(key);
  throw YamlError(where(node_) + (label.empty() ? "" : label + ": ") + message);
}

bool MapReader::has(const std::string& key) const { return static_cast<bool>(node_[key]); }

YAML::Node MapReader::get(const std::string& key) {
  read_.insert(key);
  const YAML::Node& map = node_;  // the const operator[] never inserts the key
  return map[key];
}

double MapReader::to_number(const YAML::Node& node, const std::string& key,
                            bool infinite_ok) const {
  if (!node.IsScalar()) fail(key, "expected a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + node.Scalar() + "'");
  }
  if (std::isnan(value) || (!infinite_ok && std::isinf(value)))
    fail(key, "must be finite, got '" + node.Scalar() + "'");
  return value;
}

Eigen::Vector3d MapReader::to_vec3(const YAML::Node& n, const std::string& key,
                                   bool infinite_ok) const {
  if (!n.IsSequence() || n.size() != 3) fail(key, "expected [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = to_number(n[i], key, infinite_ok);
  return v;
}

double MapReader::number(const std::string& key, double fallback) {
  const YAML::Node n = get(key);
  return n ? to_number(n, key) : fallback;
}

double MapReader::extended_number(const std::string& key, double fallback) {
  const YAML::Node n = get(key);
  return n ? to_number(n, key, true) : fallback;
}

double MapReader::number(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n) fail("", "missing required key '" + key + "'");
  return to_number(n, key);
}

int MapReader::integer(const std::string& key, int fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  const double v = to_number(n, key);
  if (v != std::floor(v) || std::abs(v) > 2147483647.0)
    fail(key, "expected an integer, got '" + n.Scalar() + "'");
  return static_cast<int>(v);
}

bool MapReader::boolean(const std::string& key, bool fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  bool value = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, value))
    fail(key, "expected true or false, got '" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "'");
  return value;
}

std::string MapReader::text(const std::string& key, const std::string& fallback) {
  const YAML::Node n = get(key);
  if (!n) return fallback;
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

std::string MapReader::text(const std::string& key) {
  if (!has(key)) fail("", "missing required key '" + key + "'");
  return text(key, "");
}

Eigen::Vector3d MapReader::vec3(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n) fail("", "missing required key '" + key + "'");
  return to_vec3(n, key, false);
}

Eigen::Vector3d MapReader::vec3(const std::string& key, const Eigen::Vector3d& fallback) {
  return has(key) ? vec3(key) : (read_.insert(key), fallback);
}

Eigen::Vector3d MapReader::extended_vec3(const std::string& key,
                                         const Eigen::Vector3d& fallback) {
  const YAML::Node n = get(key);
  return n ? to_vec3(n, key, true) : fallback;
}

Eigen::Vector3d MapReader::scalar_or_vec3(const std::string& key,
                                          const Eigen::Vector3d& fallback) {
  if (!has(key)) return fallback;
  if (static_cast<const YAML::Node&>(node_)[key].IsScalar()) return Eigen::Vector3d::Constant(number(key, 0.0));
  return vec3(key);
}

std::vector<Eigen::Vector3d> MapReader::vec3_list(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n) fail("", "missing required key '" + key + "'");
  if (!n.IsSequence()) fail(key, "expected a list of [x, y, z]");
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!e.IsSequence() || e.size() != 3) fail(key, "element " + std::to_string(i) + ": expected [x, y, z]");
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = to_number(e[k], item);
    out.push_back(v);
  }
  return out;
}

MapReader MapReader::map(const std::string& key) {
  const YAML::Node n = get(key);
  if (!n) fail("", "missing required key '" + key + "'");
  return MapReader(n, file_, key_path(key));
}

MapReader MapReader::map_or_empty(const std::string& key) {
  return MapReader(get(key), file_, key_path(key));
}

std::vector<MapReader> MapReader::map_list(const std::string& key) {
  const YAML::Node n = get(key);
  std::vector<MapReader> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "expected a list");
  for (std::size_t i = 0; i < n.size(); ++i)
    out.emplace_back(n[i], file_, key_path(key) + "[" + std::to_string(i) + "]");
  return out;
}

void MapReader::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (read_.count(key)) continue;
    std::ostringstream allowed;
    for (const std::string& k : read_) allowed << (allowed.tellp() > 0 ? ", " : "") << k;
    throw YamlError(where(it->first) + key_path(key) + ": unknown key (allowed here: " +
                    allowed.str() + ")");
  }
}

}  // namespace dodge::params
