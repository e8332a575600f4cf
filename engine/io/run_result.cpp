#include "io/run_result.hpp"

#include <cstdio>

namespace crater {

using nlohmann::json;

namespace {

// ---- reading: a missing or null member keeps the default ----
template <class T>
void get(const json& j, const char* key, T& out) {
  if (j.is_object() && j.contains(key) && !j[key].is_null()) out = j[key].get<T>();
}
const json& sub(const json& j, const char* key) {
  static const json none;
  return j.is_object() && j.contains(key) ? j[key] : none;
}

json fitJson(const analysis::PowerLawFit& f) {
  return {{"coefficient", f.coefficient()}, {"log10_coefficient", f.log10_coefficient},
          {"se_log10_coefficient", f.se_log10_coefficient}, {"exponent", f.exponent},
          {"se_exponent", f.se_exponent}, {"n", f.n}};
}
/// A power-law fit stored under `key` of j; false (f unchanged) when there is none.
bool readPowerLaw(const json& j, const char* key, analysis::PowerLawFit& f) {
  if (!j.is_object() || !j.contains(key)) return false;
  const json& o = j[key];
  get(o, "log10_coefficient", f.log10_coefficient);
  get(o, "se_log10_coefficient", f.se_log10_coefficient);
  get(o, "exponent", f.exponent);
  get(o, "se_exponent", f.se_exponent);
  get(o, "n", f.n);
  return true;
}
void putFit(json& j, const AttenuationFit& f) {
  if (!f.fitted) return;
  j["alpha"] = f.alpha;
  j["se_alpha"] = f.se_alpha;
  j["B"] = f.B;
  j["se_B"] = f.se_B;
  j["fit_points"] = f.points;
}
AttenuationFit readFit(const json& j) {
  AttenuationFit f;
  f.fitted = j.is_object() && j.contains("alpha");
  get(j, "alpha", f.alpha); get(j, "se_alpha", f.se_alpha); get(j, "B", f.B); get(j, "se_B", f.se_B);
  get(j, "fit_points", f.points);
  return f;
}

json diagnosticsJson(const DiagnosticsResult& d) {
  json probes = json::array();
  for (const auto& p : d.probes)
    probes.push_back({{"depth_m", p.depth}, {"distance_m", p.distance}, {"inside_target", p.inside},
                      {"peak_az_m_s2", p.peak_az}, {"t_peak_az_s", p.t_peak_az}, {"peak_ar_m_s2", p.peak_ar},
                      {"peak_az_filtered_m_s2", p.peak_az_filtered}, {"first_motion", p.first_motion}, {"t_first_motion_s", p.t_first_motion}});
  json out;
  out["probes"] = probes;
  const auto& pa = d.peak_acceleration;
  json pk = {{"depth_m", pa.depth},
             {"curve_columns", {"distance_m", "distance_over_R_rim", "peak_abs_az_m_s2", "filtered_peak_abs_az_m_s2"}},
             {"curve", pa.curve}, {"bandwidth_hz", pa.bandwidth}};
  if (pa.fitted) pk["fit"] = fitJson(pa.fit);
  if (pa.filtered_fitted) {
    pk["filtered_fit"] = fitJson(pa.filtered_fit);
    pk["filtered_at_rim_m_s2"] = pa.filtered_at_rim;
  }
  if (pa.fitted_cm) {
    pk["fit_cm_from_m"] = pa.fit_cm_from;
    pk["fit_cm"] = fitJson(pa.fit_cm);
    pk["filtered_fit_cm"] = fitJson(pa.filtered_fit_cm);
  }
  out["peak_vertical_acceleration"] = pk;
  json att = {{"arrived", d.attenuation.arrived}, {"t_arrival_s", d.attenuation.t_arrival}, {"P0_pa", d.P0},
              {"c_s0_m_s", d.cs0}, {"particles", d.attenuation.particles}};
  putFit(att, d.attenuation.fit);
  out["attenuation"] = att;
  json env = {{"curve_columns", {"l_over_rp", "peak_dP_over_P0"}}, {"curve", d.peak_pressure.curve},
              {"fit_range_l_over_rp", d.peak_pressure.fit_range}};
  putFit(env, d.peak_pressure.fit);
  out["peak_pressure"] = env;
  out["core_pressure"] = {{"resolved", d.core.resolved}, {"P0_pa", d.P0}, {"c_s0_m_s", d.cs0}};
  if (d.core.resolved) {
    out["core_pressure"]["peak_pa"] = d.core.peak;
    out["core_pressure"]["peak_over_P0"] = d.core.peak / d.P0;
    out["core_pressure"]["t_peak_s"] = d.core.t_peak;
  }
  return out;
}

DiagnosticsResult readDiagnostics(const json& j) {
  DiagnosticsResult d;
  d.P0 = d.cs0 = kMissing;
  for (const auto& p : sub(j, "probes")) {
    ProbeSummary s;
    get(p, "depth_m", s.depth); get(p, "distance_m", s.distance); get(p, "inside_target", s.inside);
    get(p, "peak_az_m_s2", s.peak_az); get(p, "t_peak_az_s", s.t_peak_az); get(p, "peak_ar_m_s2", s.peak_ar);
    s.peak_az_filtered = kMissing;
    get(p, "peak_az_filtered_m_s2", s.peak_az_filtered);
    get(p, "first_motion", s.first_motion); get(p, "t_first_motion_s", s.t_first_motion);
    d.probes.push_back(s);
  }
  const json& pk = sub(j, "peak_vertical_acceleration");
  get(pk, "depth_m", d.peak_acceleration.depth);
  PeakAccelerationResult& pa = d.peak_acceleration;
  for (const auto& row : sub(pk, "curve")) {  // 3 columns before the filtered peak was recorded
    std::array<double, 4> c{kMissing, kMissing, kMissing, kMissing};
    for (size_t k = 0; k < row.size() && k < 4; ++k) c[k] = row[k].is_number() ? row[k].get<double>() : kMissing;
    pa.curve.push_back(c);
  }
  pa.bandwidth = kMissing;
  pa.filtered_at_rim = kMissing;
  get(pk, "bandwidth_hz", pa.bandwidth);
  get(pk, "filtered_at_rim_m_s2", pa.filtered_at_rim);
  get(pk, "fit_cm_from_m", pa.fit_cm_from);
  pa.fitted = readPowerLaw(pk, "fit", pa.fit);
  pa.filtered_fitted = readPowerLaw(pk, "filtered_fit", pa.filtered_fit);
  pa.fitted_cm = readPowerLaw(pk, "fit_cm", pa.fit_cm);
  readPowerLaw(pk, "filtered_fit_cm", pa.filtered_fit_cm);
  const json& att = sub(j, "attenuation");
  get(att, "arrived", d.attenuation.arrived); get(att, "t_arrival_s", d.attenuation.t_arrival);
  get(att, "particles", d.attenuation.particles); get(att, "P0_pa", d.P0); get(att, "c_s0_m_s", d.cs0);
  d.attenuation.fit = readFit(att);
  const json& env = sub(j, "peak_pressure");
  get(env, "curve", d.peak_pressure.curve);
  get(env, "fit_range_l_over_rp", d.peak_pressure.fit_range);
  d.peak_pressure.fit = readFit(env);
  const json& core = sub(j, "core_pressure");
  get(core, "resolved", d.core.resolved); get(core, "peak_pa", d.core.peak); get(core, "t_peak_s", d.core.t_peak);
  get(core, "P0_pa", d.P0); get(core, "c_s0_m_s", d.cs0);
  return d;
}

json runJson(const RunInfo& r) {
  return {{"particles", r.particles},
          {"moving_particles", r.moving_particles},
          {"wall_particles", r.wall_particles},
          {"wall_thickness_m", r.wall_thickness_m},
          {"steps", r.steps},
          {"wall_s", r.wall_s},
          {"settle_wall_s", r.settle_wall_s},
          {"settle_time_s", r.settle_time_s},
          {"t_end_s", r.t_end_s},
          {"stop_reason", r.stop_reason},
          {"auto_end", {{"enabled", r.auto_end.enabled}, {"rule", r.auto_end.rule},
                        {"kinetic_fraction_last", r.auto_end.kinetic_fraction_last},
                        {"stable_checks", r.auto_end.stable_checks},
                        {"formed_s", r.auto_end.formed_s}}},
          {"resumed", r.resumed},
          {"engine_processes", r.engine_processes},
          {"escaped_particles", r.escaped_particles},
          {"escaped_particles_max", r.escaped_particles_max},
          {"energy_error", r.energy_error},
          {"stored_elastic_energy_fraction", r.stored_elastic_energy_fraction},
          {"internal_energy_deficit", r.internal_energy_deficit},
          {"dt_min_s", r.dt_min_s},
          {"dt_max_s", r.dt_max_s},
          {"max_target_speed_m_s", r.max_target_speed_m_s},
          {"threads", r.threads},
          {"particle_steps_per_s", r.particle_steps_per_s},
          {"host", r.host},
          {"suspect", r.suspect},
          {"warnings", r.warnings}};
}

/// Individual time steps: the bins' step counts (only for runs that used them).
void putTimeSteps(json& run, const RunInfo& r) {
  if (r.steps_per_bin.empty()) return;
  long total = 0;
  for (long k : r.steps_per_bin) total += k;
  run["time_steps"] = {{"scheme", "individual"}, {"cycles", r.steps}, {"particle_steps", total},
                       {"steps_per_bin", r.steps_per_bin}, {"particle_evaluations", r.particle_evaluations}};
}

RunInfo readRun(const json& j) {
  RunInfo r;
  get(j, "particles", r.particles); get(j, "moving_particles", r.moving_particles);
  get(j, "wall_particles", r.wall_particles); get(j, "wall_thickness_m", r.wall_thickness_m);
  get(j, "steps", r.steps); get(j, "wall_s", r.wall_s); get(j, "settle_wall_s", r.settle_wall_s);
  get(j, "settle_time_s", r.settle_time_s); get(j, "t_end_s", r.t_end_s); get(j, "stop_reason", r.stop_reason);
  const json& a = sub(j, "auto_end");
  get(a, "enabled", r.auto_end.enabled); get(a, "rule", r.auto_end.rule);
  get(a, "kinetic_fraction_last", r.auto_end.kinetic_fraction_last); get(a, "stable_checks", r.auto_end.stable_checks);
  get(a, "formed_s", r.auto_end.formed_s);
  get(j, "resumed", r.resumed); get(j, "engine_processes", r.engine_processes);
  get(j, "escaped_particles", r.escaped_particles); get(j, "escaped_particles_max", r.escaped_particles_max);
  get(j, "energy_error", r.energy_error); get(j, "stored_elastic_energy_fraction", r.stored_elastic_energy_fraction);
  get(j, "internal_energy_deficit", r.internal_energy_deficit); get(j, "dt_min_s", r.dt_min_s);
  get(j, "dt_max_s", r.dt_max_s); get(j, "max_target_speed_m_s", r.max_target_speed_m_s);
  get(j, "threads", r.threads); get(j, "particle_steps_per_s", r.particle_steps_per_s);
  get(j, "host", r.host);
  get(j, "suspect", r.suspect);
  get(j, "warnings", r.warnings);
  const json& ts = sub(j, "time_steps");
  get(ts, "steps_per_bin", r.steps_per_bin);
  get(ts, "particle_evaluations", r.particle_evaluations);
  return r;
}

json craterJson(const RunResult& r) {
  const CraterMetrics& c = r.crater;
  json j = {{"rim_radius_m", c.rim_radius}, {"depth_m", c.depth}, {"rim_height_m", c.rim_height},
            {"floor_m", c.floor_z}, {"rim_found", c.found}, {"apparent_found", c.apparent_found},
            {"apparent_radius_m", c.apparent_radius}, {"apparent_volume_m3", c.apparent_volume},
            {"rim_radius_se_m", c.rim_radius_se}, {"depth_se_m", c.depth_se}, {"rim_located", c.rim_located},
            {"fit_window_m", c.fit_window}, {"rim_radius_bin_m", c.rim_radius_bin}, {"depth_bin_m", c.depth_bin}};
  if (r.drift.known)
    j["drift"] = {{"window_s", r.drift.window_s}, {"rim_radius_m", r.drift.rim_radius}, {"depth_m", r.drift.depth},
                  {"apparent_radius_m", r.drift.apparent_radius}, {"apparent_volume_m3", r.drift.apparent_volume}};
  if (r.has_planform) {
    const CraterPlanform& p = r.planform;
    j["planform"] = {{"found", p.found}, {"downrange_m", p.downrange}, {"crossrange_m", p.crossrange},
                     {"x_min_m", p.x_min}, {"x_max_m", p.x_max}, {"cells", p.cells},
                     {"elongation", p.crossrange > 0 ? p.downrange / p.crossrange : 0.0}};
  }
  return j;
}

json collapseJson(const ColumnCollapseResult& c) {
  auto shape = [](const DepositShape& d) { return json{{"found", d.found}, {"radius_m", d.radius}, {"height_m", d.height}}; };
  return {{"initial", shape(c.initial)}, {"final", shape(c.final_shape)}, {"aspect_ratio", c.aspect_ratio},
          {"runout", c.runout}, {"final_height_over_R0", c.final_height}, {"kinetic_peak_J", c.kinetic_peak_J},
          {"kinetic_end_over_peak", c.kinetic_end_over_peak}, {"at_rest", c.at_rest},
          {"rest_time_s", c.rest_time_s}, {"rest_kinetic_fraction", ColumnCollapseResult::kRestFraction},
          {"energy_error_of_released", c.energy_error}};
}

ColumnCollapseResult readCollapse(const json& j) {
  ColumnCollapseResult c;
  auto shape = [](const json& s, DepositShape& d) {
    get(s, "found", d.found); get(s, "radius_m", d.radius); get(s, "height_m", d.height);
  };
  shape(sub(j, "initial"), c.initial);
  shape(sub(j, "final"), c.final_shape);
  get(j, "aspect_ratio", c.aspect_ratio); get(j, "runout", c.runout); get(j, "final_height_over_R0", c.final_height);
  get(j, "kinetic_peak_J", c.kinetic_peak_J); get(j, "kinetic_end_over_peak", c.kinetic_end_over_peak);
  get(j, "at_rest", c.at_rest); get(j, "rest_time_s", c.rest_time_s);
  get(j, "energy_error_of_released", c.energy_error);
  return c;
}

void readCrater(const json& j, RunResult& r) {
  CraterMetrics& c = r.crater;
  c.rim_radius = c.depth = c.rim_height = c.floor_z = c.apparent_radius = c.apparent_volume = kMissing;
  get(j, "rim_radius_m", c.rim_radius); get(j, "depth_m", c.depth); get(j, "rim_height_m", c.rim_height);
  get(j, "floor_m", c.floor_z); get(j, "rim_found", c.found); get(j, "apparent_found", c.apparent_found);
  get(j, "apparent_radius_m", c.apparent_radius); get(j, "apparent_volume_m3", c.apparent_volume);
  c.rim_radius_se = c.depth_se = c.fit_window = c.rim_radius_bin = c.depth_bin = kMissing;
  get(j, "rim_radius_se_m", c.rim_radius_se); get(j, "depth_se_m", c.depth_se); get(j, "rim_located", c.rim_located);
  get(j, "fit_window_m", c.fit_window); get(j, "rim_radius_bin_m", c.rim_radius_bin); get(j, "depth_bin_m", c.depth_bin);
  const json& dr = sub(j, "drift");
  r.drift.known = dr.is_object();
  get(dr, "window_s", r.drift.window_s); get(dr, "rim_radius_m", r.drift.rim_radius); get(dr, "depth_m", r.drift.depth);
  get(dr, "apparent_radius_m", r.drift.apparent_radius); get(dr, "apparent_volume_m3", r.drift.apparent_volume);
  const json& p = sub(j, "planform");
  r.has_planform = p.is_object();
  get(p, "found", r.planform.found); get(p, "downrange_m", r.planform.downrange);
  get(p, "crossrange_m", r.planform.crossrange); get(p, "x_min_m", r.planform.x_min);
  get(p, "x_max_m", r.planform.x_max); get(p, "cells", r.planform.cells);
}

void flatten(const json& j, const std::string& prefix, std::vector<std::pair<std::string, double>>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (prefix.empty() && (it.key() == "scene" || it.key() == "engine")) continue;  // not metrics
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
  } else if (j.is_number()) {
    if (std::isfinite(j.get<double>())) out.emplace_back(prefix, j.get<double>());
  } else if (j.is_boolean()) {
    out.emplace_back(prefix, j.get<bool>() ? 1.0 : 0.0);
  }
}

json scalingJson(const ScalingResult& s) {
  return {{"material", s.material}, {"target_density_kg_m3", s.target_density},
          {"projectile_density_kg_m3", s.projectile_density}, {"pi_2", s.pi_2}, {"pi_4", s.pi_4},
          {"pi_R", s.pi_R}, {"pi_R_apparent", s.pi_R_apparent}, {"experiment_a", s.experiment_a}};
}

ScalingResult readScaling(const json& j) {
  ScalingResult s;
  s.known = j.is_object();
  get(j, "material", s.material); get(j, "target_density_kg_m3", s.target_density);
  get(j, "projectile_density_kg_m3", s.projectile_density); get(j, "pi_2", s.pi_2); get(j, "pi_4", s.pi_4);
  get(j, "pi_R", s.pi_R); get(j, "pi_R_apparent", s.pi_R_apparent); get(j, "experiment_a", s.experiment_a);
  return s;
}

}  // namespace

json RunResult::toJson() const {
  json res;
  res["engine"] = {{"version", engine_version}, {"commit", engine_commit}};
  res["scene"] = scene;
  res["crater"] = craterJson(*this);
  res["projectile"] = {{"mass_kg", projectile.mass_kg}, {"particles", projectile.particles},
                       {"impact_energy_J", projectile.impact_energy_J},
                       {"modelled_fraction", projectile.modelled_fraction}};
  res["run"] = runJson(run);
  putTimeSteps(res["run"], run);
  res["energy"] = {{"kinetic_fraction", energy.kinetic}, {"internal_fraction", energy.internal},
                   {"viscous_heat_fraction", energy.viscous_heat}, {"deviatoric_work_fraction", energy.deviatoric_work},
                   {"projectile_viscous_heat_fraction", energy.projectile_viscous_heat},
                   {"boundary_work_fraction", energy.boundary_work}, {"of", energy.of}};
  if (scaling.known) res["scaling"] = scalingJson(scaling);
  if (has_diagnostics) res["diagnostics"] = diagnosticsJson(diagnostics);
  if (has_collapse) res["collapse"] = collapseJson(collapse);
  return res;
}

RunResult RunResult::fromJson(const json& j) {
  RunResult r;
  const json& e = sub(j, "engine");
  get(e, "version", r.engine_version);
  get(e, "commit", r.engine_commit);
  r.scene = sub(j, "scene");
  readCrater(sub(j, "crater"), r);
  const json& p = sub(j, "projectile");
  get(p, "mass_kg", r.projectile.mass_kg); get(p, "particles", r.projectile.particles);
  get(p, "impact_energy_J", r.projectile.impact_energy_J); get(p, "modelled_fraction", r.projectile.modelled_fraction);
  r.run = readRun(sub(j, "run"));
  const json& en = sub(j, "energy");
  get(en, "kinetic_fraction", r.energy.kinetic); get(en, "internal_fraction", r.energy.internal);
  get(en, "viscous_heat_fraction", r.energy.viscous_heat); get(en, "deviatoric_work_fraction", r.energy.deviatoric_work);
  get(en, "projectile_viscous_heat_fraction", r.energy.projectile_viscous_heat);
  get(en, "boundary_work_fraction", r.energy.boundary_work); get(en, "of", r.energy.of);
  r.scaling = readScaling(sub(j, "scaling"));
  r.has_diagnostics = sub(j, "diagnostics").is_object();
  if (r.has_diagnostics) r.diagnostics = readDiagnostics(j["diagnostics"]);
  r.has_collapse = sub(j, "collapse").is_object();
  if (r.has_collapse) r.collapse = readCollapse(j["collapse"]);
  return r;
}

std::vector<std::string> RunResult::warnings() const {
  std::vector<std::string> w;
  char b[320];
  if (std::isfinite(run.energy_error) && run.energy_error > kEnergyErrorLimit) {
    std::snprintf(b, sizeof b,
                  "energy error %.3g%% of the impact energy, above %.3g%%: the budget does not close, the crater is "
                  "not to be trusted",
                  100 * run.energy_error, 100 * kEnergyErrorLimit);
    w.push_back(b);
  }
  if (drewOnMissingEnergy()) {
    std::snprintf(b, sizeof b,
                  "the internal energy fell %.3g%% of the impact energy below the stored elastic energy "
                  "(run.internal_energy_deficit): the motion came from a numerical instability, not the impact",
                  100 * run.internal_energy_deficit);
    w.push_back(b);
  }
  return w;
}

std::vector<std::pair<std::string, double>> RunResult::metrics() const {
  std::vector<std::pair<std::string, double>> out;
  flatten(toJson(), "", out);
  return out;
}

}  // namespace crater
