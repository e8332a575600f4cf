#include "study.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "util/config_reader.hpp"
#include "util/json_path.hpp"
#include "scene/scene.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

std::string hashText(const std::string& text) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string pointId(const nlohmann::json& resolved_scene) {
  // A permission changes whether a run is accepted, not what it computes: allowing a small
  // target or more particles must not give the point another id (and orphan its results).
  nlohmann::json identity = resolved_scene;
  if (identity.contains("run")) {
    identity["run"].erase("allow_small_target");
    identity["run"].erase("max_particles");
  }
  return hashText(identity.dump());
}

std::vector<std::string> StudySpec::axisFields() const {
  std::vector<std::string> f;
  for (const auto& b : blocks)
    for (const auto* axes : {&b.grid, &b.zip})
      for (const auto& a : *axes)
        if (std::find(f.begin(), f.end(), a.field) == f.end()) f.push_back(a.field);
  return f;
}

bool StudySpec::hasReplicates() const {
  for (const auto& b : blocks)
    if ((b.has_replicates ? b.replicates : replicates).count > 1) return true;
  return false;
}

std::string StudySpec::variant() const {
  if (overrides.empty()) return "";
  json o = json::object();
  for (const auto& ov : overrides) {
    json doc = json::object();
    applyOverride(doc, ov);
    o[ov.substr(0, ov.find('='))] = valueAt(doc, ov.substr(0, ov.find('=')));
  }
  return o.dump();
}

namespace {

const std::vector<std::string> kStudyKeys = {"name", "description", "base", "set", "blocks",
                                             "grid", "zip", "replicates", "max_attempts", "max_points"};
constexpr long kMaxReplicates = 10000;

/// A member's path under `where`: "FILE: blocks[0]" + "grid" -> "FILE: blocks[0].grid"; at the
/// top ("FILE: ") no dot is added.
std::string sub(const std::string& where, const std::string& key) {
  return !where.empty() && where.back() == ' ' ? where + key : where + "." + key;
}

std::string listText(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

void checkFieldPath(const std::string& where, const std::string& field) {
  static const std::regex ok("[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)*");
  if (!std::regex_match(field, ok))
    throw SceneError(where + ": \"" + field + "\" is not a scene field path (expected e.g. target.porosity)");
}

json readSetObject(const json& j, const std::string& where) {
  if (!j.is_object()) throw SceneError(where + ": expected an object of field paths to values");
  for (auto it = j.begin(); it != j.end(); ++it) {
    checkFieldPath(where, it.key());
    if (it.value().is_array() || it.value().is_object())
      throw SceneError(sub(where, it.key()) + ": expected a single value, not a list or object");
  }
  return j;
}

std::vector<Axis> readAxes(const json& j, const std::string& where) {
  if (!j.is_object()) throw SceneError(where + ": expected an object of field paths to lists of values");
  if (j.empty()) throw SceneError(where + ": empty (give at least one field with its list of values)");
  std::vector<Axis> axes;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string at = sub(where, it.key());
    checkFieldPath(where, it.key());
    if (!it.value().is_array()) throw SceneError(at + ": expected a list of values");
    if (it.value().empty()) throw SceneError(at + ": empty list (give at least one value)");
    Axis a{it.key(), {}};
    for (const auto& v : it.value()) {
      if (!(v.is_number() || v.is_string() || v.is_boolean()))
        throw SceneError(at + ": values must be numbers, strings or booleans");
      for (const auto& w : a.values)
        if (w == v) throw SceneError(at + ": value " + v.dump() + " is listed twice");
      a.values.push_back(v);
    }
    axes.push_back(std::move(a));
  }
  return axes;
}

/// `"replicates": N`, `{"count": N, "jitter": a}` or `{"count": N, "field": "a.b", "step": s}`.
Replicates readReplicates(const json& j, const std::string& where) {
  Replicates r;
  const std::string range = "an integer in [1, " + std::to_string(kMaxReplicates) + "]";
  auto count = [&](const json& c, const std::string& at) {
    if (!c.is_number_integer() || c.get<long>() < 1 || c.get<long>() > kMaxReplicates)
      throw SceneError(at + ": expected " + range + " (runs of each point)");
    return c.get<int>();
  };
  if (j.is_number()) {
    r.count = count(j, where);
    return r;
  }
  if (!j.is_object())
    throw SceneError(where + ": expected " + range + " or an object with count and jitter, or count, field, step");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "count" && it.key() != "field" && it.key() != "step" && it.key() != "jitter")
      throw SceneError(sub(where, it.key()) + ": unknown field (expected count, jitter, field, step)");
  if (!j.contains("count")) throw SceneError(sub(where, "count") + ": required, " + range);
  r.count = count(j["count"], sub(where, "count"));
  const bool field_kind = j.contains("field") || j.contains("step");
  if (field_kind && j.contains("jitter"))
    throw SceneError(sub(where, "jitter") + ": give either jitter (the lattice) or field and step (one value), not both");
  if (j.contains("jitter")) {
    const json& a = j["jitter"];
    if (!a.is_number() || !(a.get<double>() > 0.0) || a.get<double>() > 0.25)
      throw SceneError(sub(where, "jitter") + ": expected a number in (0, 0.25] (the lattice jitter in units of h)");
    r.jitter = a.get<double>();
  }
  if (!field_kind) return r;
  r.kind = Replicates::Kind::Field;
  if (j.contains("field")) {
    if (!j["field"].is_string()) throw SceneError(sub(where, "field") + ": expected a scene field path (e.g. projectile.speed)");
    r.field = j["field"].get<std::string>();
    checkFieldPath(sub(where, "field"), r.field);
  }
  if (j.contains("step")) {
    const json& st = j["step"];
    if (!st.is_number() || !std::isfinite(st.get<double>()) || st.get<double>() == 0.0)
      throw SceneError(sub(where, "step") + ": expected a finite non-zero number (member k adds k x step to the field)");
    r.step = st.get<double>();
  }
  return r;
}

Block readBlock(const json& j, const std::string& where) {
  if (!j.is_object()) throw SceneError(where + ": expected an object with grid, zip, set and/or replicates");
  Block b;
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "grid" && it.key() != "zip" && it.key() != "set" && it.key() != "replicates")
      throw SceneError(sub(where, it.key()) + ": unknown field (expected grid, zip, set, replicates)");
  if (j.contains("replicates")) {
    b.has_replicates = true;
    b.replicates = readReplicates(j["replicates"], sub(where, "replicates"));
  }
  if (j.contains("grid")) b.grid = readAxes(j["grid"], sub(where, "grid"));
  if (j.contains("zip")) b.zip = readAxes(j["zip"], sub(where, "zip"));
  if (j.contains("set")) b.set = readSetObject(j["set"], sub(where, "set"));
  for (size_t k = 1; k < b.zip.size(); ++k)
    if (b.zip[k].values.size() != b.zip[0].values.size())
      throw SceneError(sub(sub(where, "zip"), b.zip[k].field) + ": " + std::to_string(b.zip[k].values.size()) +
                       " values, but " + b.zip[0].field + " has " + std::to_string(b.zip[0].values.size()) +
                       " (zipped lists must be equally long)");
  std::set<std::string> seen;
  for (const auto* axes : {&b.grid, &b.zip})
    for (const auto& a : *axes)
      if (!seen.insert(a.field).second)
        throw SceneError(where + ": " + a.field + " is swept in both grid and zip");
  for (auto it = b.set.begin(); it != b.set.end(); ++it)
    if (seen.count(it.key())) throw SceneError(where + ": " + it.key() + " is both swept and set");
  return b;
}

}  // namespace

StudySpec loadStudy(const std::string& file, const std::vector<std::string>& overrides) {
  StudySpec s;
  s.file = file;
  s.overrides = overrides;
  std::ifstream in(file);
  if (!in) throw SceneError(file + ": cannot open study file");
  std::stringstream buf;
  buf << in.rdbuf();
  const json j = parseStrictJson(buf.str(), file);
  s.source = j;
  if (!j.is_object()) throw SceneError(file + ": a study must be a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find(kStudyKeys.begin(), kStudyKeys.end(), it.key()) == kStudyKeys.end())
      throw SceneError(file + ": " + it.key() + ": unknown field (expected " + listText(kStudyKeys) + ")");

  if (!j.contains("name") || !j["name"].is_string()) throw SceneError(file + ": name: required, a string");
  s.name = j["name"].get<std::string>();
  if (!std::regex_match(s.name, std::regex("[A-Za-z0-9_.-]{1,64}")))
    throw SceneError(file + ": name: \"" + s.name + "\" must be 1-64 characters of A-Z a-z 0-9 _ . -");
  if (j.contains("description")) {
    if (!j["description"].is_string()) throw SceneError(file + ": description: expected a string");
    s.description = j["description"].get<std::string>();
  }
  if (j.contains("max_points")) {
    const json& m = j["max_points"];
    if (!m.is_number_integer() || m.get<long>() < 1 || m.get<long>() > 100000000)
      throw SceneError(file + ": max_points: expected an integer in [1, 100000000]");
    s.max_points = m.get<long>();
  }
  if (j.contains("max_attempts")) {
    const json& m = j["max_attempts"];
    if (!m.is_number_integer() || m.get<long>() < 1 || m.get<long>() > 100)
      throw SceneError(file + ": max_attempts: expected an integer in [1, 100]");
    s.max_attempts = m.get<int>();
  }
  if (j.contains("replicates")) s.replicates = readReplicates(j["replicates"], file + ": replicates");

  if (!j.contains("base")) throw SceneError(file + ": base: required (a scene object or a scene file path)");
  if (j["base"].is_string()) {
    fs::path p = j["base"].get<std::string>();
    if (p.is_relative()) p = fs::path(file).parent_path() / p;
    if (!fs::exists(p)) throw SceneError(file + ": base: scene file " + p.string() + " not found");
    s.base = parseJsonFile(p.string());
  } else if (j["base"].is_object()) {
    s.base = j["base"];
  } else {
    throw SceneError(file + ": base: expected a scene object or a scene file path");
  }
  if (j.contains("set")) s.set = readSetObject(j["set"], file + ": set");
  for (auto it = s.set.begin(); it != s.set.end(); ++it) setFieldByPath(s.base, it.key(), it.value(), file + ": set");

  const bool top = j.contains("grid") || j.contains("zip");
  if (top && j.contains("blocks")) throw SceneError(file + ": give either blocks or a top-level grid/zip, not both");
  if (top) {
    json b = json::object();
    if (j.contains("grid")) b["grid"] = j["grid"];
    if (j.contains("zip")) b["zip"] = j["zip"];
    s.blocks.push_back(readBlock(b, file + ": "));
  } else if (j.contains("blocks")) {
    if (!j["blocks"].is_array()) throw SceneError(file + ": blocks: expected a list of blocks");
    if (j["blocks"].empty()) throw SceneError(file + ": blocks: empty list (give at least one block)");
    for (size_t k = 0; k < j["blocks"].size(); ++k)
      s.blocks.push_back(readBlock(j["blocks"][k], file + ": blocks[" + std::to_string(k) + "]"));
  } else {
    s.blocks.push_back(Block{});  // a single point: the base scene
  }
  for (const auto& o : overrides) {
    json probe = json::object();
    applyOverride(probe, o);  // syntax check of each --set now, one line naming it
  }
  return s;
}

double StudySpec::pointCount() const {
  double n = 0.0;
  for (const Block& b : blocks) {
    double grid = 1.0;
    for (const auto& a : b.grid) grid *= double(a.values.size());
    const double zip = b.zip.empty() ? 1.0 : double(b.zip[0].values.size());
    n += grid * zip * double((b.has_replicates ? b.replicates : replicates).count);
  }
  return n;
}

namespace {

/// Where a block's points come from, for messages: "blocks[i]", "grid", "zip" or "base".
std::string blockWhere(const StudySpec& s, size_t bi) {
  return s.file + ": " + (s.source.contains("blocks") ? "blocks[" + std::to_string(bi) + "]"
                          : s.source.contains("grid") ? "grid"
                          : s.source.contains("zip")  ? "zip"
                                                      : "base");
}

/// The scene of a block's grid index gi (mixed-radix over the axes, last axis fastest) and zip
/// row zi, with the study's overrides; its axis values go into coords.
json blockScene(const StudySpec& s, const Block& b, size_t gi, size_t zi, const std::string& where, json& coords) {
  json scene = s.base;
  coords = json::object();
  for (auto it = b.set.begin(); it != b.set.end(); ++it) setFieldByPath(scene, it.key(), it.value(), where);
  size_t rem = gi;
  for (size_t k = b.grid.size(); k-- > 0;) {
    const Axis& a = b.grid[k];
    const json& v = a.values[rem % a.values.size()];
    rem /= a.values.size();
    setFieldByPath(scene, a.field, v, where + " " + a.field);
    coords[a.field] = v;
  }
  for (const Axis& a : b.zip) {
    setFieldByPath(scene, a.field, a.values[zi], where + " " + a.field);
    coords[a.field] = a.values[zi];
  }
  for (const auto& o : s.overrides) applyOverride(scene, o);
  return scene;
}

/// A jitter replicate's scene: member k draws its lattice jitter from seed k.
json withSeed(json scene, int k, const std::string& where) {
  setFieldByPath(scene, "resolution.seed", json(k), where);
  return scene;
}

/// The replicate members of one point (field kind: member 0 is the point itself, same id),
/// appended to out unless already there (shared by two blocks, or collapsed by --set).
void addMembers(const StudySpec& s, size_t bi, const json& scene, const json& coords, const std::string& where,
                std::vector<StudyPoint>& out, std::map<std::string, size_t>& index) {
  const Block& b = s.blocks[bi];
  std::string at;
  for (auto it = coords.begin(); it != coords.end(); ++it)
    at += (at.empty() ? " at " : ", ") + it.key() + " = " + it.value().dump();
  auto parsed = [&](const json& sc) {
    try {
      return parseScene(sc).resolved();
    } catch (const SceneError& e) {
      throw SceneError(where + at + ": " + e.what());
    }
  };
  const Replicates& rep = b.has_replicates ? b.replicates : s.replicates;
  const std::string rep_where = s.file + ": " + (b.has_replicates ? "blocks[" + std::to_string(bi) + "]." : "") + "replicates";
  const bool jitter = rep.count > 1 && rep.kind == Replicates::Kind::Jitter;
  json base = scene;
  if (jitter && !(valueAt(parsed(scene), "resolution").value("jitter", 0.0) > 0.0))
    setFieldByPath(base, "resolution.jitter", json(rep.jitter), rep_where + ".jitter");
  const json resolved = parsed(base);
  json base_value;
  if (rep.count > 1 && !jitter) {
    base_value = valueAt(resolved, rep.field);
    if (!base_value.is_number())
      throw SceneError(rep_where + ".field: " + rep.field + " is not a number in the scene" + at +
                       " (replicates perturb a numeric field, e.g. projectile.speed)");
  }
  std::set<std::string> member_ids;
  const std::string first_id = pointId(jitter ? parsed(withSeed(base, 0, rep_where)) : resolved);
  for (int k = 0; k < rep.count; ++k) {
    StudyPoint p;
    if (jitter) {
      p.scene = parsed(withSeed(base, k, rep_where));
    } else if (k == 0) {
      p.scene = resolved;
    } else {
      json member = base;
      setFieldByPath(member, rep.field, json(base_value.get<double>() + double(k) * rep.step), rep_where);
      p.scene = parsed(member);
    }
    p.id = pointId(p.scene);
    p.coords = coords;
    if (rep.count > 1) {
      p.coords["replicate"] = k;
      p.coords["replicate_of"] = first_id;  // the ensemble it belongs to (its member 0)
    }
    if (!member_ids.insert(p.id).second)
      throw SceneError(rep_where + ".step: " + json(rep.step).dump() + " does not change " + rep.field + " = " +
                       base_value.dump() + at + " (below its precision; give a larger step)");
    p.block = int(bi);
    if (index.count(p.id)) continue;
    index[p.id] = out.size();
    out.push_back(std::move(p));
  }
}

}  // namespace

std::vector<StudyPoint> expandStudy(const StudySpec& s) {
  // Counted before anything is expanded: a grid that multiplies to millions of points is a
  // mistake far more often than a plan, and each point is a validated scene in memory.
  const double n = s.pointCount();
  if (n > double(s.max_points)) {
    char msg[256];
    std::snprintf(msg, sizeof msg, ": the axes make %.4g points, above max_points = %ld (give a larger max_points "
                  "in the study file to run them)", n, s.max_points);
    throw SceneError(s.file + msg);
  }
  std::vector<StudyPoint> out;
  std::map<std::string, size_t> index;
  for (size_t bi = 0; bi < s.blocks.size(); ++bi) {
    const Block& b = s.blocks[bi];
    const std::string where = blockWhere(s, bi);
    size_t grid_n = 1;
    for (const auto& a : b.grid) grid_n *= a.values.size();
    const size_t zip_n = b.zip.empty() ? 1 : b.zip[0].values.size();
    for (size_t gi = 0; gi < grid_n; ++gi)
      for (size_t zi = 0; zi < zip_n; ++zi) {
        json coords;
        const json scene = blockScene(s, b, gi, zi, where, coords);
        addMembers(s, bi, scene, coords, where, out, index);
      }
  }
  return out;
}

}  // namespace crater::sweep
