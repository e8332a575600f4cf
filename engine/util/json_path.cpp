#include "util/json_path.hpp"

#include "util/config_reader.hpp"

namespace crater {

std::vector<std::string> splitPath(const std::string& path, const std::string& context) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (parts.back().empty()) throw SceneError(context + ": empty field name in path");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

const nlohmann::json* findPath(const nlohmann::json& doc, const std::string& path) {
  const nlohmann::json* node = &doc;
  size_t start = 0;
  while (start <= path.size()) {
    const size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &(*node)[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node;
}

nlohmann::json valueAt(const nlohmann::json& doc, const std::string& path) {
  const nlohmann::json* v = findPath(doc, path);
  return v ? *v : nlohmann::json();
}

void setFieldByPath(nlohmann::json& doc, const std::string& path, const nlohmann::json& value,
                    const std::string& context) {
  const std::vector<std::string> parts = splitPath(path, context);
  nlohmann::json* node = &doc;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!node->is_object()) {
      if (node->is_null()) *node = nlohmann::json::object();
      else throw SceneError(context + ": " + parts[i - 1] + " is not an object");
    }
    node = &(*node)[parts[i]];
  }
  *node = value;
}

}  // namespace crater
