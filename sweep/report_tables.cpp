#include "report_tables.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "util/config_reader.hpp"
#include "util/json_path.hpp"
#include "database.hpp"
#include "study.hpp"
#include "study_store.hpp"
#include "workdir.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Table::render(const std::string& format) const {
  std::string out;
  if (format == "csv") {
    auto cell = [](const std::string& s) {
      if (s.find_first_of(",\"\n") == std::string::npos) return s;
      std::string q = "\"";
      for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      return q + "\"";
    };
    for (size_t k = 0; k < header.size(); ++k) out += (k ? "," : "") + cell(header[k]);
    out += "\n";
    for (const auto& r : rows) {
      for (size_t k = 0; k < r.size(); ++k) out += (k ? "," : "") + cell(r[k]);
      out += "\n";
    }
  } else if (format == "md") {
    auto row = [](const std::vector<std::string>& r) {
      std::string l = "|";
      for (const auto& c : r) l += " " + c + " |";
      return l + "\n";
    };
    out += row(header);
    out += "|";
    for (size_t k = 0; k < header.size(); ++k) out += "---|";
    out += "\n";
    for (const auto& r : rows) out += row(r);
  } else if (format == "tex") {
    auto esc = [](const std::string& c) {
      std::string e;
      for (char ch : c) e += (ch == '_' || ch == '%' || ch == '&' || ch == '#') ? std::string("\\") + ch : std::string(1, ch);
      return e;
    };
    out += "\\begin{tabular}{" + std::string(header.size(), 'l') + "}\n\\hline\n";
    for (size_t k = 0; k < header.size(); ++k) out += (k ? " & " : "") + esc(header[k]);
    out += " \\\\\n\\hline\n";
    for (const auto& r : rows) {
      for (size_t k = 0; k < r.size(); ++k) out += (k ? " & " : "") + esc(r[k]);
      out += " \\\\\n";
    }
    out += "\\hline\n\\end{tabular}\n";
  } else if (format == "json") {
    json a = json::array();
    for (const auto& r : rows) {
      json o = json::object();
      for (size_t k = 0; k < header.size() && k < r.size(); ++k) {
        const std::string& s = r[k];
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (!s.empty() && end && *end == '\0') o[header[k]] = v;
        else if (s.empty()) o[header[k]] = nullptr;
        else o[header[k]] = s;
      }
      a.push_back(o);
    }
    out = a.dump(2) + "\n";
  } else {
    std::vector<size_t> w(header.size());
    for (size_t k = 0; k < header.size(); ++k) w[k] = header[k].size();
    for (const auto& r : rows)
      for (size_t k = 0; k < r.size() && k < w.size(); ++k) w[k] = std::max(w[k], r[k].size());
    auto line = [&](const std::vector<std::string>& r) {
      std::string l;
      for (size_t k = 0; k < w.size(); ++k) {
        const std::string s = k < r.size() ? r[k] : "";
        l += (k ? "  " : "") + s + std::string(w[k] - s.size(), ' ');
      }
      while (!l.empty() && l.back() == ' ') l.pop_back();
      return l + "\n";
    };
    out += line(header);
    std::vector<std::string> rule;
    for (size_t k = 0; k < w.size(); ++k) rule.push_back(std::string(w[k], '-'));
    out += line(rule);
    for (const auto& r : rows) out += line(r);
  }
  return out;
}

namespace {

struct Opened {
  StudySpec spec;
  std::unique_ptr<Workdir> wd;
  std::unique_ptr<db::Database> db;
  int64_t study = -1;
};

/// Open a study's database read-only; false (with a message) when it was never run.
bool openStudy(const std::string& file, const ViewOptions& o, Opened& s) {
  s.spec = loadStudy(file, o.overrides);
  s.wd = std::make_unique<Workdir>(o.workdir, file, s.spec.name);
  if (!fs::exists(s.wd->database())) {
    std::fprintf(stderr, "sweep: study %s has not been run (no %s)\n", s.spec.name.c_str(), s.wd->database().c_str());
    return false;
  }
  s.db = std::make_unique<db::Database>(s.wd->database(), db::Database::Mode::ReadOnly);
  db::StudyStore store(*s.db);
  s.study = store.findStudy(s.spec.name, s.spec.variant());
  if (s.study < 0) {
    std::fprintf(stderr, "sweep: study %s%s has not been run in %s\n", s.spec.name.c_str(),
                 s.spec.variant().empty() ? "" : (" with --set " + s.spec.variant()).c_str(), s.wd->root().c_str());
    return false;
  }
  return true;
}

std::string valueText(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string num(double v, const char* fmt = "%.4g") {
  char b[32];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

}  // namespace

int showStatus(const std::string& file, const ViewOptions& o) {
  Opened s;
  if (!openStudy(file, o, s)) return 1;
  db::StudyStore store(*s.db);
  const bool alive = s.wd->driverAlive();
  const auto pts = store.points(s.study);
  std::map<std::string, int> total;
  // The state a user should read: a 'running' point without a live driver was interrupted.
  auto shown = [&](const db::PointState& p) {
    if (p.status == "running" && !alive) return std::string("interrupted");
    if (p.status == "failed" && p.failures < s.spec.max_attempts) return std::string("failed");
    return p.status;
  };
  for (const auto& p : pts) total[shown(p)]++;
  std::printf("study %s: %zu points in %s (driver %s)\n", s.spec.name.c_str(), pts.size(), s.wd->root().c_str(),
              alive ? "running" : "not running");
  std::printf("  done %d, running %d, queued %d, pending %d, interrupted %d, failed %d\n", total["done"],
              total["running"], total["queued"], total["pending"], total["interrupted"], total["failed"]);
  for (const auto& field : s.spec.axisFields()) {
    std::printf("  by %s:\n", field.c_str());
    std::vector<std::string> order;
    std::map<std::string, std::map<std::string, int>> by;
    for (const auto& p : pts) {
      const json c = json::parse(p.coords_json);
      const std::string v = c.contains(field) ? valueText(c[field]) : "(not swept)";
      if (!by.count(v)) order.push_back(v);
      by[v][shown(p)]++;
    }
    for (const auto& v : order) {
      int n = 0;
      for (auto& [k, c] : by[v]) n += c;
      std::string line = "    " + v + std::string(v.size() < 12 ? 12 - v.size() : 1, ' ') + "done " +
                         std::to_string(by[v]["done"]) + "/" + std::to_string(n);
      for (auto& [k, c] : by[v])
        if (k != "done" && c > 0) line += ", " + k + " " + std::to_string(c);
      std::printf("%s\n", line.c_str());
    }
  }
  // Why each unfinished point will (or will not) run again.
  db::Statement last = s.db->prepare(
      "SELECT state, COALESCE(reason, ''), (SELECT COUNT(*) FROM attempts WHERE point_id = ?1) FROM attempts "
      "WHERE point_id = ?1 ORDER BY id DESC LIMIT 1");
  bool header = false;
  for (const auto& p : pts) {
    if (p.status == "done") continue;
    if (!header) {
      std::printf("  not done:\n");
      header = true;
    }
    last.bind(1, p.id);
    std::string why;
    const bool has = last.step();
    const std::string state = has ? last.text(0) : "", reason = has ? last.text(1) : "";
    last.reset();
    const std::string st = shown(p);
    if (st == "pending" && !has)
      why = alive ? "never run: the running driver starts it when a job slot is free" : "never run: runs at the next sweep run";
    else if (st == "pending") why = "will run again: last attempt " + state + (reason.empty() ? "" : " (" + reason + ")");
    else if (st == "interrupted") why = "will run again: its driver was stopped; resumes from its checkpoint";
    else if (st == "running") why = "running now";
    else if (st == "queued") why = "queued in SLURM";
    else if (p.failures < s.spec.max_attempts)
      why = "will run again: failed " + std::to_string(p.failures) + " of " + std::to_string(s.spec.max_attempts) +
            " allowed attempts: " + p.last_error;
    else
      why = "will not run again without --retry-failed: failed " + std::to_string(p.failures) + " times: " + p.last_error;
    std::string coords;
    const json c = json::parse(p.coords_json);
    for (auto it = c.begin(); it != c.end(); ++it) coords += (coords.empty() ? "" : " ") + it.key() + "=" + valueText(it.value());
    std::printf("    %s  %s  %s\n", p.id.c_str(), coords.c_str(), why.c_str());
  }
  return 0;
}

int showResults(const std::string& file, const ViewOptions& o) {
  Opened s;
  if (!openStudy(file, o, s)) return 1;
  db::StudyStore store(*s.db);
  Table t;
  t.header = {"point"};
  auto axes = s.spec.axisFields();
  if (s.spec.hasReplicates()) axes.push_back("replicate");  // a coordinate, not a scene field
  for (const auto& a : axes) t.header.push_back(a);
  const std::vector<std::pair<std::string, std::string>> metrics = {
      {"R_rim_m", "crater.rim_radius_m"},       {"d_c_m", "crater.depth_m"},
      {"energy_error", "run.energy_error"},     {"energy_deficit", "run.internal_energy_deficit"},
      {"viscous_heat", "energy.viscous_heat_fraction"},
      {"particles", "run.particles"},           {"steps", "run.steps"},
      {"wall_s", "run.wall_s"}};
  t.header.push_back("status");
  for (const auto& m : metrics) t.header.push_back(m.first);
  db::Statement q = s.db->prepare("SELECT value FROM metrics WHERE point_id = ?1 AND name = ?2");
  for (const auto& p : store.points(s.study)) {
    std::vector<std::string> row{p.id};
    const json c = json::parse(p.coords_json), scene = json::parse(p.scene_json);
    for (const auto& a : axes)
      row.push_back(c.contains(a) ? valueText(c[a]) : a == "replicate" ? "" : valueText(valueAt(scene, a)));
    row.push_back(p.status);
    for (const auto& m : metrics) {
      q.bind(1, p.id).bind(2, m.second);
      row.push_back(q.step() && !q.isNull(0) ? num(q.real(0), "%.6g") : "");
      q.reset();
    }
    t.rows.push_back(std::move(row));
  }
  std::cout << t.render(o.format);
  return 0;
}

int runQuery(const std::string& file, const std::string& sql, const ViewOptions& o) {
  Opened s;
  if (!openStudy(file, o, s)) return 1;
  // Convenience views of this study's points (temporary: the file is opened read-only).
  const std::string id = std::to_string(s.study);
  s.db->exec("CREATE TEMP VIEW study_points_v AS SELECT p.*, sp.ordinal, sp.coords FROM points p "
             "JOIN study_points sp ON sp.point_id = p.id WHERE sp.study_id = " + id);
  s.db->exec("CREATE TEMP VIEW study_metrics AS SELECT m.* FROM metrics m "
             "JOIN study_points sp ON sp.point_id = m.point_id WHERE sp.study_id = " + id);
  db::Statement q = s.db->prepare(sql);
  Table t;
  for (int k = 0; k < q.columns(); ++k) t.header.push_back(q.name(k));
  while (q.step()) {
    std::vector<std::string> row;
    for (int k = 0; k < q.columns(); ++k) row.push_back(q.display(k));
    t.rows.push_back(std::move(row));
  }
  std::cout << t.render(o.format);
  return 0;
}

}  // namespace crater::sweep
