#include "ingest.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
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
  const std::string text = readFile(file);
  size_t pos = text.find('\n');
  if (pos == std::string::npos) return out;
  std::vector<std::string> names;
  for (size_t a = 0; a <= pos;) {
    size_t b = text.find(',', a);
    if (b == std::string::npos || b > pos) b = pos;
    names.push_back(text.substr(a, b - a));
    a = b + 1;
  }
  const size_t cols = names.size();
  for (size_t k = 1; k < cols; ++k) out.push_back({prefix + "." + names[k], {}, {}});
  // The numbers, row by row (from_chars on the buffer: no stream per line, no locale).
  std::vector<double> all, row(cols);
  const char* p = text.c_str() + pos + 1;
  const char* end = text.c_str() + text.size();
  while (p < end) {
    size_t k = 0;
    bool ok = true;
    for (; k < cols; ++k) {
      const auto [next, ec] = std::from_chars(p, end, row[k]);
      if (ec != std::errc()) {
        // from_chars takes no "nan" with a sign or "inf" spellings of other writers: strtod does.
        char* alt = nullptr;
        row[k] = std::strtod(p, &alt);
        if (alt == p) { ok = false; break; }
        p = alt;
      } else {
        p = next;
      }
      if (k + 1 < cols && *p != ',') { ok = false; break; }
      if (k + 1 < cols) ++p;
    }
    while (p < end && *p != '\n') { ok = ok && (*p == '\r'); ++p; }  // a malformed row is skipped
    ++p;
    if (ok && k == cols) all.insert(all.end(), row.begin(), row.end());
  }
  const size_t rows = all.size() / cols;
  const size_t stride = max_rows > 0 && rows > max_rows ? (rows + max_rows - 1) / max_rows : 1;
  for (auto& s : out) {
    s.x.reserve(rows / stride + 1);
    s.value.reserve(rows / stride + 1);
  }
  for (size_t r = 0; r < rows; r += stride)
    for (size_t k = 1; k < cols; ++k) {
      out[k - 1].x.push_back(all[r * cols]);
      out[k - 1].value.push_back(all[r * cols + k]);
    }
  return out;
}

}  // namespace

bool hasResult(const std::string& point_dir) { return fs::exists(point_dir + "/result.json"); }

bool ingestPoint(db::StudyStore& store, const std::string& point_id, const std::string& point_dir, long attempt) {
  const std::string file = point_dir + "/result.json";
  const std::string text = readFile(file);
  RunResult r;
  try {
    r = RunResult::fromJson(nlohmann::json::parse(text));
  } catch (const nlohmann::json::exception& e) {
    // A damaged result (a full disk, a hand edit): this point fails with the reason and runs
    // again from scratch (the file is kept aside as evidence); the rest of the study goes on.
    std::string what = e.what();
    const auto p = what.find("parse error");
    if (p != std::string::npos) what = what.substr(p);
    const std::string reason = "points/" + point_id + "/result.json is not a valid result (" + what +
                               "); kept as result.json.damaged, the point runs again";
    std::fprintf(stderr, "sweep: point %s failed: %s\n", point_id.c_str(), reason.c_str());
    fs::rename(file, file + ".damaged");
    if (attempt <= 0) {
      db::AttemptInfo a;
      a.backend = "local";
      attempt = store.beginAttempt(point_id, a);
    }
    store.failAttempt(attempt, point_id, -1, reason, "", 0.0);
    return false;
  }
  std::vector<db::SeriesData> series;
  for (const auto& [file, prefix] : {std::pair<const char*, const char*>{"energy.csv", "energy"},
                                     {"profile.csv", "profile"},
                                     {"probes.csv", "probe"},
                                     {"crater_history.csv", "crater_history"}})
    for (auto& s : readCsvSeries(point_dir + "/" + file, prefix)) series.push_back(std::move(s));
  for (auto& s : readCsvSeries(point_dir + "/attenuation.csv", "attenuation", 4000)) series.push_back(std::move(s));
  store.ingest(point_id, attempt, text, r.metrics(), series, std::isfinite(r.run.wall_s) ? r.run.wall_s : 0.0,
               r.engine_version, r.engine_commit, r.run.host);
  return true;
}

}  // namespace crater::sweep
