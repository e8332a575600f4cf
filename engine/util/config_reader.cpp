#include "util/config_reader.hpp"

#include "util/json_path.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace crater {

namespace {
std::string fmt(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << v;
  return s.str();
}
std::string typeName(const nlohmann::json& v) { return v.type_name(); }
}  // namespace

std::string rangeText(double lo, double hi, bool hi_open, bool lo_open) {
  return std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open || std::isinf(hi) ? ")" : "]");
}

ObjectReader::ObjectReader(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {
  if (!j_.is_object())
    throw SceneError((path_.empty() ? std::string("scene") : path_) + ": expected an object, got " + typeName(j_));
}

bool ObjectReader::has(const std::string& key) const {
  used_.insert(key);
  return j_.contains(key) && !j_.at(key).is_null();
}

const nlohmann::json& ObjectReader::raw(const std::string& key) {
  used_.insert(key);
  if (!j_.contains(key)) throw SceneError(at(key) + ": missing required field");
  return j_.at(key);
}

double ObjectReader::checkRange(const std::string& key, double v, double lo, double hi, bool hi_open,
                                bool lo_open) const {
  const bool bad = !std::isfinite(v) || v < lo || v > hi || (hi_open && v >= hi) || (lo_open && v <= lo);
  if (bad) throw SceneError(at(key) + " = " + fmt(v) + " is out of range " + rangeText(lo, hi, hi_open, lo_open));
  return v;
}

double ObjectReader::number(const std::string& key, double def, double lo, double hi, bool hi_open, bool lo_open) {
  if (!has(key)) return def;
  return number(key, lo, hi, hi_open, lo_open);
}

double ObjectReader::number(const std::string& key, double lo, double hi, bool hi_open, bool lo_open) {
  const auto& v = raw(key);
  if (!v.is_number())
    throw SceneError(at(key) + ": expected a number in " + rangeText(lo, hi, hi_open, lo_open) + ", got " + typeName(v));
  return checkRange(key, v.get<double>(), lo, hi, hi_open, lo_open);
}

long ObjectReader::integer(const std::string& key, long def, long lo, long hi) {
  if (!has(key)) return def;
  const auto& v = raw(key);
  if (!v.is_number_integer())
    throw SceneError(at(key) + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "], got " + typeName(v));
  const long x = v.get<long>();
  if (x < lo || x > hi)
    throw SceneError(at(key) + " = " + std::to_string(x) + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return x;
}

bool ObjectReader::boolean(const std::string& key, bool def) {
  if (!has(key)) return def;
  const auto& v = raw(key);
  if (!v.is_boolean()) throw SceneError(at(key) + ": expected true or false, got " + typeName(v));
  return v.get<bool>();
}

std::string ObjectReader::string(const std::string& key, const std::string& def) {
  if (!has(key)) return def;
  const auto& v = raw(key);
  if (!v.is_string()) throw SceneError(at(key) + ": expected a string, got " + typeName(v));
  return v.get<std::string>();
}

std::string ObjectReader::choice(const std::string& key, const std::string& def, const std::vector<std::string>& allowed) {
  const std::string s = string(key, def);
  for (const auto& a : allowed)
    if (a == s) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw SceneError(at(key) + " = \"" + s + "\" is not one of: " + list);
}

ObjectReader ObjectReader::object(const std::string& key) {
  const auto& v = raw(key);
  if (!v.is_object()) throw SceneError(at(key) + ": expected an object, got " + typeName(v));
  return ObjectReader(v, at(key));
}

void ObjectReader::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it)
    if (!used_.count(it.key())) throw SceneError(at(it.key()) + ": unknown field");
}

void applyOverride(nlohmann::json& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw SceneError("--set " + assignment + ": expected FIELD.PATH=VALUE");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    value = text;  // a bare word, e.g. material=glass
  }
  setFieldByPath(doc, path, value, "--set " + path);
}

nlohmann::json parseJsonFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw SceneError(file + ": cannot open file");
  std::stringstream buf;
  buf << in.rdbuf();
  try {
    return nlohmann::json::parse(buf.str());
  } catch (const nlohmann::json::parse_error& e) {
    std::string msg = e.what();
    const auto p = msg.find("parse error");
    throw SceneError(file + ": JSON syntax error: " + (p == std::string::npos ? msg : msg.substr(p)));
  }
}

}  // namespace crater
