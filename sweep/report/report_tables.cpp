#include "report/report_tables.hpp"

#include <algorithm>

#include "report/ensemble.hpp"
#include "util/config_reader.hpp"

namespace crater::sweep {

const std::vector<ReportTableKind>& reportTables() {
  static const std::vector<ReportTableKind> k = {
      {"runs", "one row per run: crater, apparent crater, attenuation and core fits, cost", runsTable},
      {"scaling", "pi-scaling fit per material (a, mu, b, C0), the core-pressure fit and a of the apparent radius",
       scalingTable},
      {"convergence", "R_rim against the swept resolution or target radius, its change against the reference",
       convergenceTable},
      {"porosity-poisson", "R_rim and d_c per material, porosity and Poisson ratio", porosityPoissonTable},
      {"collapse", "column collapse per point, replicates pooled: aspect ratio H0/R0, runout (R_final - R0)/R0 "
                   "(mean, se), H_final/R0, time to rest, energy error, and the shares of the released potential "
                   "energy the viscosity, the deviatoric stress and the floor took", collapseTable},
      {"ensemble", "each point's replicate members pooled: mean, sd, se and range of R_rim, d_c, apparent crater",
       ensembleTable},
      {"extrapolation", "per scheme swept over 3 or more h: R_rim, d_c and the apparent radius at the three finest, "
                        "the observed order, the value extrapolated to h -> 0 and the finest run's grid convergence "
                        "index (Richardson; Celik et al. 2008)", extrapolationTable},
      {"published", "the 8 published runs (docs/model.md 5) beside this study's runs of the same sand and speed "
                    "(porosity 0.4, Poisson 0.25): R_rim, d_c, alpha and B with the difference per cell",
       publishedTable}};
  return k;
}

std::vector<std::string> reportTableNames() {
  std::vector<std::string> n;
  for (const auto& k : reportTables()) n.push_back(k.name);
  return n;
}

Table reportTable(const std::string& name, const std::vector<PointData>& pts, const std::string& axis) {
  for (const auto& k : reportTables())
    if (name == k.name) return k.make(pts, axis);
  std::string list;
  for (const auto& n : reportTableNames()) list += (list.empty() ? "" : ", ") + n;
  throw SceneError("--table " + name + ": expected one of " + list);
}

Table runsTable(const std::vector<PointData>& pts, const std::string&) {
  // One row per run. R_rim and d_c carry their fits' standard errors (one run's surface noise;
  // "~" marks a crest too flat to locate); the seismic columns are the raw peak's decay against
  // distance / R_rim, then the accelerometer's (filtered) peak at the rim and its decay against
  // distance / R_rim and against distance in cm (docs/model.md 6; measure/peak_acceleration.hpp).
  Table t;
  t.header = {"run", "geometry", "material", "v_imp_m_s", "R_rim_cm", "d_c_cm", "R_app_cm", "V_app_cm3",
              "R_app_drift_pct", "t_end_ms", "alpha", "B", "alpha_peak", "core_P_over_P0", "k_seismic",
              "a_z_rim_m_s2", "a_z_rim_filtered_m_s2", "k_filtered", "k_cm", "k_filtered_cm", "particles", "wall_s"};
  for (const auto& p : pts) {
    const RunResult& r = p.result;
    const CraterMetrics& c = r.crater;
    const DiagnosticsResult& d = r.diagnostics;
    const double core = d.core.resolved ? d.core.peak / d.P0 : NAN;
    const PeakAccelerationResult& pk = d.peak_acceleration;
    auto withSe = [&](double v, double se) {
      const std::string flat = c.found && !c.rim_located && std::isfinite(c.rim_radius_se) ? " ~" : "";
      return std::isfinite(se) ? pm(100 * v, 100 * se, "%.3f") + flat : fmt(100 * v, "%.3f");
    };
    const double drift = r.drift.known && c.apparent_radius > 0 ? 100 * r.drift.apparent_radius / c.apparent_radius : NAN;
    auto k = [](bool fitted, const analysis::PowerLawFit& f) { return fitted ? pm(f.exponent, f.se_exponent) : ""; };
    t.rows.push_back({p.id.substr(0, 8), geometryOf(p), materialOf(p), fmt(speedOf(p)), withSe(c.rim_radius, c.rim_radius_se),
                      withSe(c.depth, c.depth_se), c.apparent_found ? fmt(100 * c.apparent_radius, "%.3f") : "",
                      c.apparent_found ? fmt(1e6 * c.apparent_volume, "%.2f") : "", fmt(drift, "%+.2f"),
                      fmt(1e3 * r.run.t_end_s, "%.0f"),
                      d.attenuation.fit.fitted ? fmt(d.attenuation.fit.alpha, "%.3f") : "",
                      d.attenuation.fit.fitted ? fmt(d.attenuation.fit.B, "%.3f") : "",
                      d.peak_pressure.fit.fitted ? fmt(d.peak_pressure.fit.alpha, "%.3f") : "", fmt(core, "%.4g"),
                      k(pk.fitted, pk.fit), pk.fitted ? fmt(pk.fit.coefficient(), "%.3g") : "",
                      pk.filtered_fitted ? fmt(pk.filtered_at_rim, "%.3g") : "", k(pk.filtered_fitted, pk.filtered_fit),
                      k(pk.fitted_cm, pk.fit_cm), k(pk.fitted_cm, pk.filtered_fit_cm),
                      r.run.particles ? fmt(double(r.run.particles), "%.0f") : "", fmt(r.run.wall_s, "%.1f")});
  }
  return t;
}

Table collapseTable(const std::vector<PointData>& pts, const std::string&) {
  // One row per column, its replicate members (study "replicates", e.g. lattice jitter) pooled:
  // the runout's mean and standard error, so that a change with h can be read against its
  // scatter (one glass run at a = 1, h = 0.258 cm, varies by sd 0.05: docs/validation.md).
  Table t;
  t.header = {"run", "geometry", "material", "members", "H0_over_R0", "R0_cm", "runout", "runout_se",
              "H_final_over_R0", "at_rest", "t_rest_s", "KE_end_over_peak", "energy_error", "viscous_share",
              "deviatoric_share", "floor_share", "particles", "wall_s"};
  for (const auto& g : ensembleGroups(pts)) {
    std::vector<const PointData*> m;
    for (const PointData* p : g.members)
      if (p->result.has_collapse) m.push_back(p);  // a column on a floor
    if (m.empty()) continue;
    auto over = [&](auto field) {
      std::vector<double> v;
      for (const PointData* p : m) v.push_back(field(p->result));
      return spread(v);
    };
    const bool all_rest = std::all_of(m.begin(), m.end(), [](const PointData* p) { return p->result.collapse.at_rest; });
    // Where the released potential energy went (blank for results that gave fractions of 1 J).
    const bool shares = std::all_of(m.begin(), m.end(), [](const PointData* p) {
      return p->result.energy.of == "released potential energy";
    });
    auto share = [&](double EnergyFractions::*f) {
      return shares ? fmt(over([&](const RunResult& r) { return r.energy.*f; }).mean, "%.3f") : std::string();
    };
    const Spread runout = over([](const RunResult& r) { return r.collapse.runout; });
    t.rows.push_back({m.front()->id.substr(0, 8), geometryOf(*m.front()), materialOf(*m.front()),
                      std::to_string(m.size()), fmt(over([](const RunResult& r) { return r.collapse.aspect_ratio; }).mean, "%.3f"),
                      fmt(100 * over([](const RunResult& r) { return r.collapse.initial.radius; }).mean, "%.3f"),
                      fmt(runout.mean, "%.3f"), fmt(runout.se, "%.3f"),  // no se (blank) for one member
                      fmt(over([](const RunResult& r) { return r.collapse.final_height; }).mean, "%.3f"),
                      all_rest ? "yes" : "no",
                      all_rest ? fmt(over([](const RunResult& r) { return r.collapse.rest_time_s; }).mean, "%.3f") : "",
                      fmt(over([](const RunResult& r) { return r.collapse.kinetic_end_over_peak; }).max, "%.2e"),
                      fmt(over([](const RunResult& r) { return r.collapse.energy_error; }).max, "%.3g"),
                      share(&EnergyFractions::viscous_heat), share(&EnergyFractions::deviatoric_work),
                      share(&EnergyFractions::boundary_work),
                      fmt(over([](const RunResult& r) { return double(r.run.particles); }).mean, "%.0f"),
                      fmt(over([](const RunResult& r) { return r.run.wall_s; }).mean, "%.1f")});
  }
  return t;
}

Table ensembleTable(const std::vector<PointData>& pts, const std::string&) {
  // One row per point of the study, its replicate members pooled (study.hpp: "replicates").
  // Means and standard errors in columns of their own, for scripts that read the CSV.
  Table t;
  t.header = {"point", "geometry", "members", "rim_found", "R_rim_mean_cm", "R_rim_sd_cm", "R_rim_se_cm",
              "R_rim_min_cm", "R_rim_max_cm", "d_c_mean_cm", "d_c_se_cm", "t_end_mean_ms", "energy_error_max",
              "wall_s_mean", "R_app_mean_cm", "R_app_se_cm", "V_app_mean_cm3", "V_app_se_cm3", "t_end_range_ms",
              "k_filtered_mean", "k_filtered_se", "k_filtered_cm_mean", "k_filtered_cm_se", "a_z_rim_filtered_mean_m_s2",
              "a_z_rim_filtered_se_m_s2", "suspect"};
  for (const auto& g : ensembleGroups(pts)) {
    const GroupStats st = statsOf(g);
    t.rows.push_back({g.label, geometryOf(*g.members.front()), std::to_string(g.members.size()), std::to_string(st.found),
                      fmt(st.R.mean, "%.3f"), fmt(st.R.sd, "%.3f"), fmt(st.R.se, "%.3f"), fmt(st.R.min, "%.3f"),
                      fmt(st.R.max, "%.3f"), fmt(st.d.mean, "%.3f"), fmt(st.d.se, "%.3f"), fmt(st.t_end_ms.mean, "%.1f"),
                      fmt(st.energy_error_max, "%.3g"), fmt(st.wall.mean, "%.1f"), fmt(st.R_app.mean, "%.3f"),
                      fmt(st.R_app.se, "%.3f"), fmt(st.V_app.mean, "%.2f"), fmt(st.V_app.se, "%.2f"),
                      fmt(st.t_end_ms.max - st.t_end_ms.min, "%.0f"), fmt(st.k_filtered.mean, "%.3f"),
                      fmt(st.k_filtered.se, "%.3f"), fmt(st.k_filtered_cm.mean, "%.3f"), fmt(st.k_filtered_cm.se, "%.3f"),
                      fmt(st.a_rim_filtered.mean, "%.4g"), fmt(st.a_rim_filtered.se, "%.3g"),
                      std::to_string(st.suspect)});
  }
  return t;
}

}  // namespace crater::sweep
