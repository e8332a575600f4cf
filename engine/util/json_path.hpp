#pragma once
/// @file json_path.hpp
/// @brief Dotted paths into JSON documents ("target.porosity"): the one walker the scene
/// overrides, the study axes and the sweep's indexed columns use.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace crater {

/// The parts of a dotted path; throws SceneError (prefixed by `context`) on an empty part.
std::vector<std::string> splitPath(const std::string& path, const std::string& context);
/// The value at a dotted path, or nullptr when some part is absent.
const nlohmann::json* findPath(const nlohmann::json& doc, const std::string& path);
/// The value at a dotted path, or null.
nlohmann::json valueAt(const nlohmann::json& doc, const std::string& path);
/// Set the member at a dotted path, creating objects on the way; `context` prefixes errors
/// (e.g. "--set target.porosity").
void setFieldByPath(nlohmann::json& doc, const std::string& path, const nlohmann::json& value,
                    const std::string& context);

}  // namespace crater
