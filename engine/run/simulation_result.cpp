// The result of a finished run (result.json) and its tables, from the simulation's state.
#include <omp.h>
#include <unistd.h>

#include <cmath>

#include "pi_scaling.hpp"
#include "run/simulation.hpp"
#include "scene/lattice.hpp"
#include "scene/setup.hpp"
#include "version.hpp"

namespace crater {

namespace {

/// Where the energy is at the end (energy.csv's last row), as fractions of what the run was
/// given: the impact energy, or a released column's potential energy released (as fractions of
/// 1 J they would read as shares: 0.006 of it was 71% of a column's 8.5 mJ, docs/validation.md).
EnergyFractions energyShares(const std::vector<EnergyBudget>& records, double impact, bool column) {
  const EnergyBudget& last = records.back();
  const double released = records.front().gravitational - last.gravitational;
  const double given = impact > 0.0 ? impact : column && released > 0.0 ? released : kMissing;
  return {last.kinetic / given,
          last.internal / given,
          last.viscous_heat / given,
          last.deviatoric_work / given,
          last.projectile_viscous_heat / given,
          last.boundary_work / given,
          impact > 0.0 ? "impact energy" : std::isfinite(given) ? "released potential energy" : ""};
}

}  // namespace

ScalingResult Simulation::scalingOf(const RunResult& res) const {
  ScalingResult s;
  if (!scene_.projectile.present) return s;
  const Material& t = materials_[kTargetMaterial];
  s.known = true;
  s.material = t.name;
  s.target_density = t.referenceDensity();
  s.projectile_density = materials_[kProjectileMaterial].referenceDensity();
  if (t.crater_scaling.known) s.experiment_a = t.crater_scaling.a;
  const auto& p = scene_.projectile;
  if (!(p.speed > 0.0)) return s;
  auto groups = [&](double R) {
    return analysis::piGroups(R, s.target_density, res.projectile.mass_kg, scene_.gravity, p.radius, p.speed,
                              s.projectile_density);
  };
  const analysis::PiGroups g = groups(res.crater.rim_radius);
  s.pi_2 = g.pi_2;
  s.pi_4 = g.pi_4;
  if (res.crater.found) s.pi_R = g.pi_R;
  if (res.crater.apparent_found) s.pi_R_apparent = groups(res.crater.apparent_radius).pi_R;
  return s;
}

RunResult Simulation::makeResult(const CraterMetrics& cm, const SurfaceProfile& fin, double wall) const {
  RunResult res;
  res.engine_version = kVersion;
  res.engine_commit = kCommit;
  res.scene = scene_.resolved();
  res.crater = cm;
  res.drift = history_.drift();
  if (scene_.geometry == Geometry::ThreeD) {
    double level = 0.0;
    int cnt = 0;
    for (double z : initial_profile_.z)
      if (std::isfinite(z)) { level += z; ++cnt; }
    res.has_planform = true;
    res.planform = measurePlanform(P_, ev_.neighbourCounts(), profileOptions(), cnt ? level / cnt : 0.0,
                                   scene_.symmetry_x, scene_.symmetry_y);
  }
  size_t moving = 0, fixed = 0, proj = 0;
  for (size_t i = 0; i < P_.size(); ++i) {
    if (P_.fixed[i]) ++fixed; else ++moving;
    if (P_.body[i] == kProjectile) ++proj;
  }
  // The whole body's mass and energy (a quarter target carries a quarter of them); the energy
  // budget (energy.csv, run.energy_error) is of the modelled part.
  const double fraction = scene_.modelledFraction();
  const double impact = energy_.impactEnergy();
  res.projectile = {projectileMass() / fraction, proj, impact / fraction, fraction};
  RunInfo& r = res.run;
  r.particles = P_.size();
  r.moving_particles = moving;
  r.wall_particles = fixed;
  r.wall_thickness_m = wallThickness(scene_);
  r.steps = steps_;
  r.wall_s = wall;
  r.settle_wall_s = settle_wall_;
  r.settle_time_s = settle_time_;
  r.t_end_s = t_;
  r.stop_reason = stopped() ? "crater_stopped_growing" : "end_time";
  r.auto_end = {scene_.run.auto_end, AutoEndRule::kText, history_.rule().kinetic_fraction, history_.rule().stable,
                history_.rule().formed_t >= 0.0 ? history_.rule().formed_t : kMissing};
  r.resumed = attempts_ > 1;
  r.engine_processes = attempts_;
  r.escaped_particles = escapedParticles();
  r.escaped_particles_max = watch_.escaped_max;
  r.energy_error = energyError();
  r.stored_elastic_energy_fraction = impact > 0 ? energy_.storedEnergy() / impact : 0.0;
  r.internal_energy_deficit = energyDeficit();
  r.dt_min_s = watch_.dt_min;
  r.dt_max_s = watch_.dt_max;
  r.max_target_speed_m_s = watch_.max_speed_target;
  r.threads = omp_get_max_threads();
  if (scene_.individual_steps) {
    r.steps_per_bin = block_.steps_per_bin;
    while (!r.steps_per_bin.empty() && r.steps_per_bin.back() == 0) r.steps_per_bin.pop_back();
    r.particle_evaluations = block_.particle_evaluations;
  }
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  r.host = host;
  r.particle_steps_per_s = wall > settle_wall_ ? double(P_.size()) * steps_ / (wall - settle_wall_) : 0.0;
  const TargetSpec& T = scene_.target;
  const bool column = !scene_.projectile.present && T.shape == TargetShape::Cylinder && T.walls != WallKind::Shell;
  res.energy = energyShares(energy_.records(), impact, column);
  res.scaling = scalingOf(res);
  res.run.warnings = res.warnings();
  res.run.suspect = !res.run.warnings.empty();
  res.has_diagnostics = true;
  res.diagnostics = diag_.finish(cm);
  if (column) {
    // A column released on its floor; the floor's top is the fixed layer's upper face, or the
    // slip floor's plane.
    TargetSpec W = T;
    W.shell = wallThickness(scene_);
    const double top = T.walls == WallKind::SlipFloor ? slipFloorZ(W, scene_.h) : -(T.depth - W.shell);
    res.has_collapse = true;
    res.collapse = columnCollapse(initial_profile_, fin, top, energy_.records());
  }
  return res;
}

NamedTables Simulation::outputTables(const SurfaceProfile& fin) const {
  NamedTables t;
  CsvTable prof;
  prof.columns = {"r_m", "z_surface_m", "z_initial_m"};
  for (size_t b = 0; b < fin.r.size(); ++b)
    prof.rows.push_back({fin.r[b], fin.z[b], b < initial_profile_.z.size() ? initial_profile_.z[b] : NAN});
  t.emplace_back("profile.csv", std::move(prof));
  t.emplace_back("energy.csv", energy_.table());
  // The crater as it formed (the automatic end's data), to see when and how it stopped growing.
  t.emplace_back("crater_history.csv", history_.table());
  t.emplace_back("profile_history.csv", history_.profileTable());
  for (auto& d : diag_.tables()) t.push_back(std::move(d));
  return t;
}

}  // namespace crater
