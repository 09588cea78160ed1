// Field-by-field reading of YAML files (scene files, MoveIt planning scenes and requests):
// every error names the file, the field path ("world.collision_objects[2].primitives[0]") and
// the line, and says what was expected and what was found.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "adcc/base/errors.h"
#include "adcc/base/types.h"
#include "adcc/base/utf8.h"

namespace adcc::internal {

class YamlFields {
 public:
  explicit YamlFields(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }

  // "got ..." half of an expected/got message.
  static std::string Describe(const YAML::Node& n) {
    if (!n.IsDefined()) return "nothing";
    switch (n.Type()) {
      case YAML::NodeType::Map:
        return "a map";
      case YAML::NodeType::Sequence:
        return "a list of " + std::to_string(n.size());
      case YAML::NodeType::Scalar:
        return "'" + n.Scalar() + "'";
      case YAML::NodeType::Null:
        return "nothing (null)";
      case YAML::NodeType::Undefined:
        return "nothing";
    }
    return "?";
  }
  static std::string Line(const YAML::Node& n) {
    if (!n.IsDefined()) return "";
    const YAML::Mark m = n.Mark();
    return m.is_null() ? "" : " (line " + std::to_string(m.line + 1) + ")";
  }
  [[noreturn]] void Fail(const std::string& field, const YAML::Node& n,
                         const std::string& message) const {
    throw SceneFileError(path_, field, message + Line(n));
  }
  [[noreturn]] void Expected(const std::string& field, const YAML::Node& n,
                             const std::string& what) const {
    Fail(field, n, "expected " + what + ", got " + Describe(n));
  }

  // Typo protection: every key of `map` must be in `allowed`, once.
  void CheckKeys(const YAML::Node& map, const std::string& field,
                 const std::vector<std::string>& allowed) const {
    if (!map.IsMap()) Expected(field, map, "a map");
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const YAML::Node& key = kv.first;
      const std::string where = field.empty() ? "" : field;
      if (!key.IsScalar()) Expected(where, key, "a key name");
      const std::string k = key.Scalar();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(field.empty() ? k : field + "." + k, key,
             "unknown key '" + k + "' (expected one of: " + list + ")");
      }
      if (!seen.insert(k).second)
        Fail(field.empty() ? k : field + "." + k, key, "duplicate key '" + k + "'");
    }
  }

  static std::string Join(const std::string& field, const std::string& key) {
    return field.empty() ? key : field + "." + key;
  }

  double Number(const YAML::Node& n, const std::string& field,
                const char* what = "a finite number") const {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      Expected(field, n, what);
    return v;
  }
  double Positive(const YAML::Node& n, const std::string& field) const {
    const double v = Number(n, field, "a positive number");
    if (!(v > 0.0)) Expected(field, n, "a positive number");
    return v;
  }
  std::string String(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar() || n.Scalar().empty()) Expected(field, n, "a non-empty string");
    return n.Scalar();
  }
  // A name from the file, made valid UTF-8 (file paths stay as they are: they must still open).
  std::string Text(const YAML::Node& n, const std::string& field) const { return ValidUtf8(String(n, field)); }
  bool Bool(const YAML::Node& n, const std::string& field) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) Expected(field, n, "true or false");
    return v;
  }
  Vec3 Vector3(const YAML::Node& n, const std::string& field, bool positive = false) const {
    const char* what = positive ? "a list of 3 positive numbers" : "a list of 3 numbers";
    if (!n.IsSequence() || n.size() != 3) Expected(field, n, what);
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      v[i] = positive ? Positive(n[i], f) : Number(n[i], f);
    }
    return v;
  }
  const YAML::Node Require(const YAML::Node& map, const std::string& key,
                           const std::string& field) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) Fail(Join(field, key), map, "missing required key '" + key + "'");
    return n;
  }

  /// A point as [x, y, z] or {x:, y:, z:} (geometry_msgs/Point, Vector3).
  Vec3 Point(const YAML::Node& n, const std::string& field) const {
    if (n.IsMap()) {
      CheckKeys(n, field, {"x", "y", "z"});
      return Vec3(Number(Require(n, "x", field), Join(field, "x")), Number(Require(n, "y", field), Join(field, "y")),
                  Number(Require(n, "z", field), Join(field, "z")));
    }
    return Vector3(n, field);
  }

  /// A rotation as [x, y, z, w] (ROS order) or {x:, y:, z:, w:}. A quaternion of length 0 (or
  /// not finite) is an error; one within 1 % of unit length is normalised (files round), any
  /// other length is an error too: it is more likely a wrong field than a rotation.
  Eigen::Quaterniond Quaternion(const YAML::Node& n, const std::string& field) const {
    double v[4];
    if (n.IsMap()) {
      CheckKeys(n, field, {"x", "y", "z", "w"});
      const char* keys[4] = {"x", "y", "z", "w"};
      for (int i = 0; i < 4; ++i) v[i] = Number(Require(n, keys[i], field), Join(field, keys[i]));
    } else {
      if (!n.IsSequence() || n.size() != 4) Expected(field, n, "a quaternion [x, y, z, w]");
      for (int i = 0; i < 4; ++i) v[i] = Number(n[i], field + "[" + std::to_string(i) + "]");
    }
    Eigen::Quaterniond q(v[3], v[0], v[1], v[2]);
    const double norm = q.norm();
    if (!(norm > 0.0)) Fail(field, n, "a quaternion of length 0 is not a rotation");
    if (std::abs(norm - 1.0) > 1e-2)
      Fail(field, n, "a quaternion of length " + std::to_string(norm) + " is not a rotation (expected length 1)");
    return q.normalized();
  }

 protected:
  std::string path_;
};

}  // namespace adcc::internal
