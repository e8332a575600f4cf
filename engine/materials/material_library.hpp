#pragma once
/// @file material_library.hpp
/// @brief The material library: named material definitions as JSON (the built-in
/// engine/materials/library.json, plus a scene's own "materials"), resolved into the immutable
/// Material a run uses.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "materials/material.hpp"

namespace crater {

/// Material definitions (before porosity / Poisson ratio of a target are applied), as JSON.
class MaterialLibrary {
 public:
  /// The built-in library (engine/materials/library.json, compiled in).
  static MaterialLibrary builtin();
  /// Add or override entries; throws SceneError naming "materials.<name>.<field>".
  void merge(const nlohmann::json& overrides, const std::string& path = "materials");
  bool contains(const std::string& name) const;
  std::vector<std::string> names() const;
  /// Resolve a named material. Granular materials take the target porosity and Poisson ratio.
  Material resolve(const std::string& name, double porosity, double poisson, const std::string& path) const;
  Material resolve(const std::string& name, const std::string& path) const { return resolve(name, 0.4, 0.25, path); }

 private:
  nlohmann::json entries_ = nlohmann::json::object();
  std::string canonical(const std::string& name, const std::string& path) const;
};

}  // namespace crater
