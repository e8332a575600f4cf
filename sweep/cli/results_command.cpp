/// @file results_command.cpp
/// @brief `sweep results` (one row per point: swept parameters and crater metrics) and
/// `sweep query` (one read-only SQL statement on the study's database).
#include <cstdio>
#include <iostream>

#include "cli/commands.hpp"
#include "report/table.hpp"
#include "util/json_path.hpp"

namespace crater::sweep::cli {

namespace {
using nlohmann::json;
std::string valueText(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }
}  // namespace

void setupResults(CLI::App& app, StudyArgs& a) {
  auto* c = app.add_subcommand("results", "one row per point: swept parameters and crater metrics");
  addStudyArgs(c, a);
  c->add_option("--format", a.view.format, "table, csv or json")->check(CLI::IsMember({"table", "csv", "json"}));
}

int runResults(const StudyArgs& a) {
  const OpenedStudy s = openStudy(a.study, a.view);
  db::StudyStore store(*s.db);
  Table t;
  t.header = {"point"};
  auto axes = s.spec.axisFields();
  if (s.spec.hasReplicates()) axes.push_back("replicate");  // a coordinate, not a scene field
  for (const auto& ax : axes) t.header.push_back(ax);
  const std::vector<std::pair<std::string, std::string>> metrics = {
      {"R_rim_m", "crater.rim_radius_m"},       {"d_c_m", "crater.depth_m"},
      {"energy_error", "run.energy_error"},     {"energy_deficit", "run.internal_energy_deficit"},
      {"viscous_heat", "energy.viscous_heat_fraction"},
      {"particles", "run.particles"},           {"steps", "run.steps"},
      {"wall_s", "run.wall_s"}};
  t.header.push_back("status");
  t.header.push_back("quality");  // "suspect": RunResult::warnings (energy budget off, instability)
  for (const auto& m : metrics) t.header.push_back(m.first);
  db::Statement q = s.db->prepare("SELECT value FROM metrics WHERE point_id = ?1 AND name = ?2");
  for (const auto& p : store.points(s.study)) {
    std::vector<std::string> row{p.id};
    const json c = json::parse(p.coords_json), scene = json::parse(p.scene_json);
    for (const auto& ax : axes)
      row.push_back(c.contains(ax) ? valueText(c[ax]) : ax == "replicate" ? "" : valueText(valueAt(scene, ax)));
    row.push_back(db::toString(p.status));
    const std::string result = p.status == db::PointStatus::Done ? store.resultJson(p.id) : "";
    row.push_back(result.empty() ? ""
                  : RunResult::fromJson(nlohmann::json::parse(result)).warnings().empty() ? "ok" : "suspect");
    for (const auto& m : metrics) {
      q.bind(1, p.id).bind(2, m.second);
      row.push_back(q.step() && !q.isNull(0) ? fmt(q.real(0), "%.6g") : "");
      q.reset();
    }
    t.rows.push_back(std::move(row));
  }
  std::cout << t.render(a.view.format);
  return 0;
}

void setupQuery(CLI::App& app, QueryArgs& a) {
  auto* c = app.add_subcommand("query", "run read-only SQL on the study's database (views: study_points_v, study_metrics)");
  addStudyArgs(c, a);
  c->add_option("sql", a.sql, "SQL")->required();
  c->add_option("--format", a.view.format, "table, csv, json or md")->check(CLI::IsMember({"table", "csv", "json", "md"}));
  c->add_option("--timeout", a.timeout_s, "stop a statement still running after this many seconds (0: no limit)")
      ->check(CLI::Range(0.0, 1e6));
  c->add_option("--limit", a.limit, "print at most this many rows (0: all)")->check(CLI::Range(0L, 1000000000L));
}

int runQuery(const QueryArgs& a) {
  const OpenedStudy s = openStudy(a.study, a.view);
  // The file's views (schema migration 3) narrowed to this study, with the same columns; built
  // from the tables, so a database written before the views existed has them here too.
  const std::string id = std::to_string(s.study);
  s.db->exec("CREATE TEMP VIEW study_points_v AS SELECT sp.study_id, p.*, sp.ordinal, sp.coords FROM points p "
             "JOIN study_points sp ON sp.point_id = p.id WHERE sp.study_id = " + id);
  s.db->exec("CREATE TEMP VIEW study_metrics AS SELECT sp.study_id, m.* FROM metrics m "
             "JOIN study_points sp ON sp.point_id = m.point_id WHERE sp.study_id = " + id);
  db::Statement q = s.db->prepareQuery(a.sql);
  Table t;
  for (int k = 0; k < q.columns(); ++k) t.header.push_back(q.name(k));
  s.db->setTimeLimit(a.timeout_s);
  long more = 0;
  try {
    while (q.step()) {
      if (a.limit > 0 && long(t.rows.size()) >= a.limit) {
        ++more;
        continue;
      }
      std::vector<std::string> row;
      for (int k = 0; k < q.columns(); ++k) row.push_back(q.display(k));
      t.rows.push_back(std::move(row));
    }
  } catch (const db::DbError&) {
    if (!s.db->timedOut()) throw;
    char msg[160];
    std::snprintf(msg, sizeof msg, "the statement was stopped after %g s (--timeout; 0 for no limit)",
                  a.timeout_s);
    throw db::DbError(msg);
  }
  std::cout << t.render(a.view.format);
  if (more > 0)
    std::cerr << "sweep query: " << more << " more row" << (more > 1 ? "s" : "") << " not printed (--limit "
              << a.limit << "; 0 for all)\n";
  return 0;
}

}  // namespace crater::sweep::cli
