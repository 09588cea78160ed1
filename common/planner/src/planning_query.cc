#include "adcc/planner/planning_query.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "adcc/base/errors.h"
#include "adcc/base/utf8.h"
#include "adcc/scene/compiled_scene.h"

namespace adcc {
namespace {

namespace fs = std::filesystem;

// The reader of one file: every error names the file, the field (queries[i].start[j]) and the
// line, so a bad entry in a 36-dof list is found at once.
class QueryParser {
 public:
  explicit QueryParser(std::string path) : path_(std::move(path)) {}

  QueryFile Parse(const YAML::Node& root) const {
    Keys(root, "", {"scene", "queries"});
    QueryFile file;
    file.scene = Resolve(Text(Required(root, "scene", ""), "scene"));
    const YAML::Node list = Required(root, "queries", "");
    if (!list.IsSequence() || list.size() == 0) Expected("queries", list, "a non-empty list of queries");
    std::set<std::string> names;
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node& n = list[i];
      std::string field = "queries[" + std::to_string(i) + "]";
      if (!n.IsMap()) Expected(field, n, "a map");
      PlanningQuery q;
      q.name = Text(Required(n, "name", field), field + ".name");
      if (!names.insert(q.name).second) Fail(field + ".name", n["name"], "duplicate query name '" + q.name + "'");
      field += " ('" + q.name + "')";  // later messages name the query too
      Keys(n, field, {"name", "description", "start", "goal"});
      if (n["description"]) q.description = Text(n["description"], field + ".description");
      q.start = Configuration(Required(n, "start", field), field + ".start");
      const YAML::Node goal = n["goal"];
      if (goal.IsDefined() && !goal.IsNull()) {
        q.goal = Configuration(goal, field + ".goal");
        if (q.goal->size() != q.start.size())
          Fail(field + ".goal", goal,
               "has " + std::to_string(q.goal->size()) + " values but start has " + std::to_string(q.start.size()));
      }
      file.queries.push_back(std::move(q));
    }
    return file;
  }

 private:
  static std::string Got(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing";
    if (n.IsMap()) return "a map";
    if (n.IsSequence()) return "a list of " + std::to_string(n.size());
    return "'" + n.Scalar() + "'";
  }
  [[noreturn]] void Fail(const std::string& field, const YAML::Node& n, const std::string& message) const {
    const bool marked = n.IsDefined() && !n.Mark().is_null();
    throw InputError(path_, field, message + (marked ? " (line " + std::to_string(n.Mark().line + 1) + ")" : ""));
  }
  [[noreturn]] void Expected(const std::string& field, const YAML::Node& n, const std::string& what) const {
    Fail(field, n, "expected " + what + ", got " + Got(n));
  }
  void Keys(const YAML::Node& map, const std::string& field, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) Expected(field, map, "a map");
    for (const auto& kv : map) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (!allowed.count(key)) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Fail(field.empty() ? key : field + "." + key, kv.first,
             "unknown key '" + key + "' (expected one of: " + list + ")");
      }
    }
  }
  YAML::Node Required(const YAML::Node& map, const std::string& key, const std::string& field) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) Fail(field.empty() ? key : field + "." + key, map, "missing required key '" + key + "'");
    return n;
  }
  std::string Text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar() || n.Scalar().empty()) Expected(field, n, "a non-empty string");
    return ValidUtf8(n.Scalar());
  }
  Config Configuration(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() == 0) Expected(field, n, "a non-empty list of joint values");
    Config q(static_cast<Eigen::Index>(n.size()));
    for (size_t j = 0; j < n.size(); ++j) {
      double v = 0.0;
      if (!n[j].IsScalar() || !YAML::convert<double>::decode(n[j], v) || !std::isfinite(v))
        Expected(field + "[" + std::to_string(j) + "]", n[j], "a finite number");
      q[static_cast<Eigen::Index>(j)] = v;
    }
    return q;
  }
  // builtin:NAME stays; a relative scene file is next to the query file.
  std::string Resolve(const std::string& scene) const {
    if (scene.rfind("builtin:", 0) == 0 || fs::path(scene).is_absolute()) return scene;
    const fs::path base = fs::path(path_).parent_path();
    return (base.empty() ? fs::path(scene) : (base / scene).lexically_normal()).string();
  }

  std::string path_;
};

}  // namespace

QueryFile LoadQueryFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the query file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "cannot read the query file");
  YAML::Node root;
  try {
    root = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError(path, "",
                     "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  try {
    return QueryParser(path).Parse(root);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", std::string("malformed query file: ") + e.what());
  }
}

void ValidateQuery(const PlanningQuery& query, size_t index, const CompiledScene& scene, const std::string& source) {
  const std::string field = "queries[" + std::to_string(index) + "] ('" + query.name + "')";
  auto check = [&](const Config& q, const char* which) {
    try {
      scene.ValidateConfig(q, "");
    } catch (const ConfigurationError& e) {
      // With an empty source the message is "<element>: <reason>" or "<reason>".
      std::string reason = e.what();
      if (!e.element().empty()) reason = reason.substr(e.element().size() + 2);
      const std::string where = field + "." + which + (e.element().empty() ? "" : " " + e.element());
      throw ConfigurationError(source, where, reason + " (scene " + std::string(scene.name()) + ")");
    }
  };
  check(query.start, "start");
  if (query.goal) check(*query.goal, "goal");
}

void ValidateQueryFile(const QueryFile& file, const CompiledScene& scene, const std::string& source) {
  for (size_t i = 0; i < file.queries.size(); ++i) ValidateQuery(file.queries[i], i, scene, source);
}

}  // namespace adcc
