// `sweep report --table convergence`: R_rim against the swept resolution or target radius.
#include <algorithm>
#include <set>

#include "report/ensemble.hpp"
#include "report/report_tables.hpp"
#include "util/json_path.hpp"

namespace crater::sweep {

namespace {

std::string convergenceAxis(const std::vector<PointData>& pts, const std::string& axis) {
  if (!axis.empty()) return axis;
  std::set<double> h, r;
  for (const auto& p : pts) {
    h.insert(p.scene["resolution"]["h"].get<double>());
    if (p.scene["target"].contains("radius") && p.scene["target"]["radius"].is_number())
      r.insert(p.scene["target"]["radius"].get<double>());
  }
  return r.size() > h.size() ? "target.radius" : "resolution.h";
}

double axisValue(const PointData& p, const std::string& ax) {
  const nlohmann::json v = valueAt(p.scene, ax);
  return v.is_number() ? v.get<double>() : NAN;
}

std::string count(double v) { return fmt(v, "%.0f"); }
double particles(const PointData& p) { return p.result.run.particles ? double(p.result.run.particles) : NAN; }

/// With replicates: one row per point, its members' mean rim (over those that found one) with
/// its standard error, and the mean cost of one run.
Table pooledConvergence(const std::string& ax, bool by_h, std::vector<EnsembleGroup> groups) {
  auto key = [&](const EnsembleGroup& g) { return axisValue(*g.members.front(), ax); };
  std::stable_sort(groups.begin(), groups.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  std::vector<GroupStats> rows;
  for (const auto& g : groups) rows.push_back(statsOf(g));
  Table t;
  t.header = {ax, "members", "R_rim_cm", "R_rim_se_cm", "change_vs_reference_pct", "d_c_cm", "particles", "steps",
              "wall_s", "reference"};
  const size_t ref = by_h ? 0 : groups.size() - 1;  // the finest h or the largest target
  for (size_t i = 0; i < groups.size(); ++i) {
    const double R = rows[i].R.mean, R0 = rows[ref].R.mean;
    t.rows.push_back({fmt(key(groups[i]), "%.5g"), std::to_string(groups[i].members.size()), fmt(R, "%.3f"),
                      fmt(rows[i].R.se, "%.3f"), fmt(100 * (R - R0) / R0, "%+.1f"), fmt(rows[i].d.mean, "%.3f"),
                      count(particles(*groups[i].members.front())), count(rows[i].steps.mean),
                      fmt(rows[i].wall.mean, "%.1f"), i == ref ? "yes" : ""});
  }
  return t;
}

}  // namespace

Table convergenceTable(const std::vector<PointData>& pts, const std::string& axis) {
  const std::string ax = convergenceAxis(pts, axis);
  const bool by_h = ax == "resolution.h";
  auto groups = ensembleGroups(pts);
  if (std::any_of(groups.begin(), groups.end(), [](const EnsembleGroup& g) { return g.members.size() > 1; }))
    return pooledConvergence(ax, by_h, groups);
  std::vector<const PointData*> v;
  for (const auto& p : pts) v.push_back(&p);
  std::sort(v.begin(), v.end(), [&](auto* a, auto* b) { return axisValue(*a, ax) < axisValue(*b, ax); });
  // Reference: the finest run (smallest h) or the largest target.
  const PointData* ref = v.empty() ? nullptr : (by_h ? v.front() : v.back());
  Table t;
  t.header = {ax, "R_rim_cm", "change_vs_reference_pct", "d_c_cm", "particles", "steps", "wall_s", "reference"};
  for (const auto* p : v) {
    const double R = p->result.crater.rim_radius, R0 = ref->result.crater.rim_radius;
    const RunInfo& r = p->result.run;
    t.rows.push_back({fmt(axisValue(*p, ax), "%.5g"), fmt(100 * R, "%.3f"), fmt(100 * (R - R0) / R0, "%+.1f"),
                      fmt(100 * p->result.crater.depth, "%.3f"), count(particles(*p)),
                      count(r.steps > 0 ? double(r.steps) : NAN), fmt(r.wall_s, "%.1f"), p == ref ? "yes" : ""});
  }
  return t;
}

}  // namespace crater::sweep
