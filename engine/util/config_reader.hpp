#pragma once
/// @file config_reader.hpp
/// @brief Typed, validated reading of a JSON object: every error names the field's path and
/// the allowed range, and keys the reader was not asked for are rejected.
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace crater {

/// A bad input: one line, naming the field.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads the members of one JSON object under a path such as "target".
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& j, std::string path);
  /// The full path of a member, e.g. "target.porosity".
  std::string at(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  /// The member is given; a null member is an error (leave a field out for its default).
  bool has(const std::string& key) const;
  /// The member is given and not null (for the fields where null means "none").
  bool hasValue(const std::string& key) const;
  const nlohmann::json& raw(const std::string& key);

  /// A number in [lo, hi] (or [lo, hi) when hi_open), with a default when absent.
  double number(const std::string& key, double def, double lo, double hi, bool hi_open = false,
                bool lo_open = false);
  /// A required number.
  double number(const std::string& key, double lo, double hi, bool hi_open = false, bool lo_open = false);
  long integer(const std::string& key, long def, long lo, long hi);
  bool boolean(const std::string& key, bool def);
  std::string string(const std::string& key, const std::string& def);
  /// A string out of a closed set of choices.
  std::string choice(const std::string& key, const std::string& def, const std::vector<std::string>& allowed);
  ObjectReader object(const std::string& key);
  /// Throws on any member that was never asked for.
  void finish() const;

 private:
  const nlohmann::json& j_;
  std::string path_;
  mutable std::set<std::string> used_;
  double checkRange(const std::string& key, double v, double lo, double hi, bool hi_open, bool lo_open) const;
};

/// "[lo, hi)" style text of a range.
std::string rangeText(double lo, double hi, bool hi_open, bool lo_open);

/// Apply "a.b.c=value" to a JSON document (value parsed as JSON, else taken as a string).
void applyOverride(nlohmann::json& doc, const std::string& assignment);

/// Parse JSON text, rejecting duplicate keys; a syntax error (a number out of range too) is a
/// one-line SceneError naming `where` and the field it is in.
nlohmann::json parseStrictJson(const std::string& text, const std::string& where);
/// A JSON file, parsed as parseStrictJson does.
nlohmann::json parseJsonFile(const std::string& file);

}  // namespace crater
