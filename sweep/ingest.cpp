#include "ingest.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "workdir.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void flatten(const json& j, const std::string& prefix, std::map<std::string, double>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (prefix.empty() && (it.key() == "scene" || it.key() == "engine")) continue;  // not metrics
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
  } else if (j.is_number()) {
    out[prefix] = j.get<double>();
  } else if (j.is_boolean()) {
    out[prefix] = j.get<bool>() ? 1.0 : 0.0;
  }
}

/// Columns of a CSV with a header: the first column is the abscissa of the others.
std::vector<db::SeriesData> readCsvSeries(const std::string& file, const std::string& prefix) {
  std::vector<db::SeriesData> out;
  if (!fs::exists(file)) return out;
  std::istringstream in(readFile(file));
  std::string line;
  if (!std::getline(in, line)) return out;
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  for (size_t k = 1; k < names.size(); ++k) out.push_back({prefix + "." + names[k], {}, {}});
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string c;
    std::vector<double> v;
    while (std::getline(ls, c, ',')) v.push_back(std::strtod(c.c_str(), nullptr));
    if (v.size() != names.size()) continue;
    for (size_t k = 1; k < names.size(); ++k) {
      out[k - 1].x.push_back(v[0]);
      out[k - 1].value.push_back(v[k]);
    }
  }
  return out;
}

}  // namespace

bool hasResult(const std::string& point_dir) { return fs::exists(point_dir + "/result.json"); }

void ingestPoint(db::StudyStore& store, const std::string& point_id, const std::string& point_dir, long attempt) {
  const std::string text = readFile(point_dir + "/result.json");
  const json r = json::parse(text);
  std::map<std::string, double> metrics;
  flatten(r, "", metrics);
  std::vector<db::SeriesData> series = readCsvSeries(point_dir + "/energy.csv", "energy");
  for (auto& s : readCsvSeries(point_dir + "/profile.csv", "profile")) series.push_back(std::move(s));
  for (auto& s : readCsvSeries(point_dir + "/probes.csv", "probe")) series.push_back(std::move(s));
  for (auto& s : readCsvSeries(point_dir + "/crater_history.csv", "crater_history")) series.push_back(std::move(s));
  const double wall = r.contains("run") ? r["run"].value("wall_s", 0.0) : 0.0;
  const std::string version = r.contains("engine") ? r["engine"].value("version", "") : "";
  const std::string commit = r.contains("engine") ? r["engine"].value("commit", "") : "";
  store.ingest(point_id, attempt, text, metrics, series, wall, version, commit);
}

}  // namespace crater::sweep
