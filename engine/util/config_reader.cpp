#include "util/config_reader.hpp"

#include "util/json_path.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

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
  if (j_.contains(key) && j_.at(key).is_null())
    throw SceneError(at(key) + ": null is not a value here (leave the field out for its default)");
  return j_.contains(key);
}

bool ObjectReader::hasValue(const std::string& key) const {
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

namespace {

/// The dotted path of the member being read at byte `offset` of JSON text ("" at the top): a
/// syntax or range error names the field it is in.
std::string pathAtOffset(const std::string& text, size_t offset) {
  struct Frame {
    bool object;
    std::string key;
    long index = 0;
  };
  std::vector<Frame> stack;
  std::string str, pending;
  bool in_string = false, escape = false, expect_key = false;
  for (size_t i = 0; i < text.size() && i < offset; ++i) {
    const char c = text[i];
    if (in_string) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') { in_string = false; if (expect_key) pending = str; }
      else str += c;
      continue;
    }
    switch (c) {
      case '"': in_string = true; str.clear(); break;
      case '{': stack.push_back({true, "", 0}); expect_key = true; break;
      case '[': stack.push_back({false, "", 0}); expect_key = false; break;
      case '}': case ']': if (!stack.empty()) stack.pop_back(); expect_key = false; break;
      case ':': if (!stack.empty() && stack.back().object) stack.back().key = pending; expect_key = false; break;
      case ',':
        if (!stack.empty() && stack.back().object) { expect_key = true; stack.back().key.clear(); }
        else if (!stack.empty()) ++stack.back().index;
        break;
      default: break;
    }
  }
  std::string path;
  for (const Frame& f : stack) {
    const std::string part = f.object ? f.key : "[" + std::to_string(f.index) + "]";
    if (part.empty()) break;
    path += (path.empty() || !f.object ? "" : ".") + part;
  }
  return path;
}

}  // namespace

nlohmann::json parseStrictJson(const std::string& text, const std::string& where) {
  // Duplicate keys are kept silently by most JSON readers (the last wins); in a scene or a study
  // they are almost always a mistake, so they are refused with the key's path.
  std::vector<std::set<std::string>> keys;
  std::vector<std::string> path;
  std::string last_key;
  auto cb = [&](int, nlohmann::json::parse_event_t ev, nlohmann::json& parsed) {
    switch (ev) {
      case nlohmann::json::parse_event_t::object_start:
        keys.emplace_back();
        path.push_back(last_key);
        last_key.clear();
        break;
      case nlohmann::json::parse_event_t::object_end:
        keys.pop_back();
        path.pop_back();
        break;
      case nlohmann::json::parse_event_t::key: {
        last_key = parsed.get<std::string>();
        if (!keys.back().insert(last_key).second) {
          std::string p;
          for (size_t i = 1; i < path.size(); ++i) p += path[i] + ".";
          throw SceneError(where + ": " + p + last_key + ": duplicate key");
        }
        break;
      }
      case nlohmann::json::parse_event_t::array_start:
        path.push_back(last_key);
        break;
      case nlohmann::json::parse_event_t::array_end:
        path.pop_back();
        break;
      default:
        break;
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, cb);
  } catch (const nlohmann::json::parse_error& e) {
    std::string msg = e.what();
    const auto p = msg.find("parse error");
    if (p != std::string::npos) msg = msg.substr(p);
    const std::string field = pathAtOffset(text, e.byte > 0 ? e.byte - 1 : 0);
    throw SceneError(where + ": " + (field.empty() ? "" : field + ": ") + "not valid JSON: " + msg);
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double ("number overflow parsing '1e400'"): find it to name its field.
    std::string msg = e.what();
    const auto q1 = msg.find('\''), q2 = msg.rfind('\'');
    const std::string token = q1 != std::string::npos && q2 > q1 ? msg.substr(q1 + 1, q2 - q1 - 1) : "";
    const size_t at = token.empty() ? std::string::npos : text.find(token);
    const std::string field = at == std::string::npos ? "" : pathAtOffset(text, at);
    throw SceneError(where + ": " + (field.empty() ? "" : field + ": ") + "the number " + token +
                     " is beyond the range of a double (about 1.8e308)");
  }
}


nlohmann::json parseJsonFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw SceneError(file + ": cannot open file");
  std::stringstream buf;
  buf << in.rdbuf();
  return parseStrictJson(buf.str(), file);
}

}  // namespace crater
