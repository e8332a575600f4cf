/// @file status_command.cpp
/// @brief `sweep status`: done / running / queued / pending / interrupted / failed, overall and
/// per axis value, and why each unfinished point will (or will not) run again.
#include <cstdio>
#include <map>

#include "cli/commands.hpp"

namespace crater::sweep::cli {

namespace {

using nlohmann::json;

std::string valueText(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

/// The state a user should read: a running point without a live driver was interrupted.
std::string shownStatus(const db::PointState& p, bool driver_alive) {
  if (p.status == db::PointStatus::Running && !driver_alive) return "interrupted";
  return db::toString(p.status);
}

void printByAxis(const OpenedStudy& s, const std::vector<db::PointState>& pts, bool alive) {
  for (const auto& field : s.spec.axisFields()) {
    std::printf("  by %s:\n", field.c_str());
    std::vector<std::string> order;
    std::map<std::string, std::map<std::string, int>> by;
    for (const auto& p : pts) {
      const json c = json::parse(p.coords_json);
      const std::string v = c.contains(field) ? valueText(c[field]) : "(not swept)";
      if (!by.count(v)) order.push_back(v);
      by[v][shownStatus(p, alive)]++;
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
}

/// Why an unfinished point will (or will not) run again; `state`/`reason`: its last attempt's.
std::string whyNotDone(const OpenedStudy& s, const db::PointState& p, bool alive, bool has_attempt,
                       const std::string& state, const std::string& reason) {
  const std::string st = shownStatus(p, alive);
  const int max = s.spec.max_attempts;
  if (st == "pending" && !has_attempt)
    return alive ? "never run: the running driver starts it when a job slot is free" : "never run: runs at the next sweep run";
  if (st == "pending") return "will run again: last attempt " + state + (reason.empty() ? "" : " (" + reason + ")");
  if (st == "interrupted") return "will run again: its driver was stopped; resumes from its checkpoint";
  if (st == "running") return "running now";
  if (st == "queued") return "queued in SLURM";
  if (p.failures < max)
    return "will run again: failed " + std::to_string(p.failures) + " of " + std::to_string(max) +
           " allowed attempts: " + p.last_error;
  return "will not run again without --retry-failed: failed " + std::to_string(p.failures) + " times: " + p.last_error;
}

void printNotDone(const OpenedStudy& s, const std::vector<db::PointState>& pts, bool alive) {
  db::Statement last = s.db->prepare(
      "SELECT state, COALESCE(reason, '') FROM attempts WHERE point_id = ?1 ORDER BY id DESC LIMIT 1");
  bool header = false;
  for (const auto& p : pts) {
    if (p.status == db::PointStatus::Done) continue;
    if (!header) {
      std::printf("  not done:\n");
      header = true;
    }
    last.bind(1, p.id);
    const bool has = last.step();
    const std::string state = has ? last.text(0) : "", reason = has ? last.text(1) : "";
    last.reset();
    std::string coords;
    const json c = json::parse(p.coords_json);
    for (auto it = c.begin(); it != c.end(); ++it) coords += (coords.empty() ? "" : " ") + it.key() + "=" + valueText(it.value());
    std::printf("    %s  %s  %s\n", p.id.c_str(), coords.c_str(), whyNotDone(s, p, alive, has, state, reason).c_str());
  }
}

}  // namespace

void setupStatus(CLI::App& app, StudyArgs& a) {
  addStudyArgs(app.add_subcommand("status", "done / running / pending / failed, overall and per axis value"), a);
}

int runStatus(const StudyArgs& a) {
  const OpenedStudy s = openStudy(a.study, a.view);
  db::StudyStore store(*s.db);
  const bool alive = s.wd->driverAlive();
  const auto pts = store.points(s.study);
  std::map<std::string, int> total;
  for (const auto& p : pts) total[shownStatus(p, alive)]++;
  std::printf("study %s: %zu points in %s (driver %s)\n", s.spec.name.c_str(), pts.size(), s.wd->root().c_str(),
              alive ? "running" : "not running");
  std::printf("  done %d, running %d, queued %d, pending %d, interrupted %d, failed %d\n", total["done"],
              total["running"], total["queued"], total["pending"], total["interrupted"], total["failed"]);
  printByAxis(s, pts, alive);
  printNotDone(s, pts, alive);
  return 0;
}

}  // namespace crater::sweep::cli
