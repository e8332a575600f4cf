#include "ingest.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "io/run_result.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;

namespace {

/// Columns of a CSV with a header: the first column is the abscissa of the others. With
/// `max_rows`, every k-th row only, so that at most that many are kept (the attenuation
/// snapshot holds one row per particle; its figure needs a few thousand).
std::vector<db::SeriesData> readCsvSeries(const std::string& file, const std::string& prefix, size_t max_rows = 0) {
  std::vector<db::SeriesData> out;
  if (!fs::exists(file)) return out;
  std::istringstream in(readFile(file));
  std::string line;
  if (!std::getline(in, line)) return out;
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  for (size_t k = 1; k < names.size(); ++k) out.push_back({prefix + "." + names[k], {}, {}});
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<double> v;
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
    if (v.size() == names.size()) rows.push_back(std::move(v));
  }
  const size_t stride = max_rows > 0 && rows.size() > max_rows ? (rows.size() + max_rows - 1) / max_rows : 1;
  for (size_t r = 0; r < rows.size(); r += stride)
    for (size_t k = 1; k < names.size(); ++k) {
      out[k - 1].x.push_back(rows[r][0]);
      out[k - 1].value.push_back(rows[r][k]);
    }
  return out;
}

}  // namespace

bool hasResult(const std::string& point_dir) { return fs::exists(point_dir + "/result.json"); }

void ingestPoint(db::StudyStore& store, const std::string& point_id, const std::string& point_dir, long attempt) {
  const std::string text = readFile(point_dir + "/result.json");
  const RunResult r = RunResult::fromJson(nlohmann::json::parse(text));
  std::vector<db::SeriesData> series;
  for (const auto& [file, prefix] : {std::pair<const char*, const char*>{"energy.csv", "energy"},
                                     {"profile.csv", "profile"},
                                     {"probes.csv", "probe"},
                                     {"crater_history.csv", "crater_history"}})
    for (auto& s : readCsvSeries(point_dir + "/" + file, prefix)) series.push_back(std::move(s));
  for (auto& s : readCsvSeries(point_dir + "/attenuation.csv", "attenuation", 4000)) series.push_back(std::move(s));
  store.ingest(point_id, attempt, text, r.metrics(), series, std::isfinite(r.run.wall_s) ? r.run.wall_s : 0.0,
               r.engine_version, r.engine_commit);
}

}  // namespace crater::sweep
