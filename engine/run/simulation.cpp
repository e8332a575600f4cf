#include "run/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/vtk_writer.hpp"
#include "run/progress.hpp"
#include "scene/lattice.hpp"
#include "scene/particle_count.hpp"
#include "scene/setup.hpp"
#include "util/config_reader.hpp"

namespace crater {

namespace {
std::vector<Material> runMaterials(const Scene& s) {
  std::vector<Material> m{s.targetMaterial()};
  m.push_back(s.projectile.present ? s.projectileMaterial() : s.library.resolve("polycarbonate", "projectile.material"));
  return m;
}
/// A particle whose position, velocity and density are all finite.
bool finiteState(const Particles& P, size_t i) {
  return std::isfinite(P.x[i].squaredNorm() + P.v[i].squaredNorm() + P.rho[i]);
}
}  // namespace

Simulation::Simulation(Scene scene)
    : scene_(std::move(scene)),
      materials_(runMaterials(scene_)),
      cfg_(solverConfigFor(scene_, materials_[kTargetMaterial])),
      ev_(cfg_, materials_),
      scene_key_(scene_.resolved().dump()) {
  diag_.configure(scene_, materials_[kTargetMaterial], ev_);
}

// ---- the run, top-down ----

int Simulation::threadsFor(int requested) const {
  // No more threads than the particles keep busy: below about kParticlesPerThread per thread
  // the threads wait for each other at every loop more than they work (a 114-ring run took 29 s
  // on 2 threads beside another job, 0.1 s on one).
  const int wanted = requested > 0 ? requested : omp_get_max_threads();
  const double particles = countParticles(scene_).total;
  return std::max(1, std::min(wanted, int(particles / kParticlesPerThread)));
}

RunResult Simulation::run(const RunOptions& o) {
  omp_set_num_threads(threadsFor(o.threads));
  attempt_start_ = std::chrono::steady_clock::now();
  std::filesystem::create_directories(o.out_dir);
  const std::string ckpt = (std::filesystem::path(o.out_dir) / "checkpoint.bin").string();
  const bool resumed = o.resume && std::filesystem::exists(ckpt) && loadCheckpoint(ckpt);
  if (!resumed) {
    wall_before_ = 0.0;
    attempts_ = 1;
    prepareTarget();
    settle_wall_ = wallTime();
    strike();
    resetWatch();
    snapshot(o.out_dir, 0);
    ev_.invalidate();  // step 0 is a checkpoint boundary too
    if (scene_.run.checkpoint_steps > 0) saveCheckpoint(ckpt);
  }
  if (scene_.run.checkpoint_steps > 0) setCheckpointFile(ckpt);
  // Segments end at the snapshot times (one segment without snapshots).
  const int segments = std::max(scene_.run.snapshots, 1);
  for (; segment_ <= segments && !stopped(); ++segment_) {
    runUntil(scene_.run.end_time * segment_ / segments, o.progress);
    snapshot(o.out_dir, segment_);
  }
  segment_ = segments;
  setCheckpointFile("");
  const double wall = wallTime();
  SurfaceProfile fin;
  const CraterMetrics cm = crater(&fin);
  const RunResult result = makeResult(cm, fin, wall);
  writeRunOutputs(o.out_dir, result, outputTables(fin));
  std::filesystem::remove(ckpt);  // the result is final; the checkpoint is no longer needed
  return result;
}

void Simulation::prepareTarget() {
  P_ = Particles{};
  buildTarget(scene_, materials_[kTargetMaterial], P_);
  if (P_.size() == 0) throw SceneError("target: no particle inside the target at this resolution");
  settle();
  for (size_t i = 0; i < P_.size(); ++i) {
    P_.v[i].setZero();
    P_.u[i] = P_.u_viscous[i] = P_.u_deviatoric[i] = 0.0;
  }
  Rates r;
  ev_.evaluate(P_, r);
  initial_profile_ = surfaceProfile(P_, ev_.neighbourCounts(), profileOptions());
  t_ = 0.0;
  steps_ = 0;
}

void Simulation::settle() {
  // Damped relaxation of the discretised lithostatic state to the SPH equilibrium. The damping
  // rate is ~ twice the lowest compressional eigenfrequency pi c / (2 D) of the column (critical
  // damping), with c the bulk sound speed at mid depth; 30 e-folds of it.
  const auto& g = materials_[kTargetMaterial].granular;
  const double depth = scene_.target.shape == TargetShape::Hemisphere ? scene_.target.radius : scene_.target.depth;
  const double p_mid = std::max(g.rho0() * scene_.gravity * 0.5 * depth, 1.0);
  const double c_mid = g.bulk_sound_speed(p_mid, g.density(p_mid));
  const double rate = M_PI * c_mid / depth;
  settle_time_ = scene_.run.settle_time >= 0.0 ? scene_.run.settle_time : (scene_.gravity > 0 ? 30.0 / rate : 0.0);
  if (settle_time_ <= 0.0) return;
  SolverConfig damped = cfg_;
  damped.damping_rate = rate;
  damped.viscosity_switch = false;  // one lithostatic start for every viscosity scheme
  RateEvaluator ev(damped, materials_);
  Integrator integ;
  double t = 0.0;
  while (t < settle_time_ * (1.0 - 1e-12)) t += integ.step(P_, ev, settle_time_ - t);
}

void Simulation::strike() {
  if (scene_.projectile.present) buildProjectile(scene_, materials_[kProjectileMaterial], P_);
  // The switch starts from its floor everywhere (docs/model.md 1b): the impact raises it.
  if (cfg_.viscosity_switch)
    for (size_t i = 0; i < P_.size(); ++i) P_.visc_factor[i] = P_.body[i] == kProjectile ? 1.0 : cfg_.visc_factor_min;
  double impact = 0.0;
  for (size_t i = 0; i < P_.size(); ++i)
    if (P_.body[i] == kProjectile) impact += 0.5 * P_.mass[i] * P_.v[i].squaredNorm();
  wall_internal0_ = 0.0;
  for (size_t i = 0; i < P_.size(); ++i)
    if (P_.fixed[i]) wall_internal0_ += P_.mass[i] * P_.u[i];
  t_ = 0.0;
  steps_ = 0;
  const double interval = scene_.run.energy_interval > 0 ? scene_.run.energy_interval : scene_.run.end_time / 500.0;
  energy_.start(interval, wall_internal0_, storedElasticEnergy(P_, materials_), impact);
  history_.start(scene_.run.end_time / 100.0, scene_.run.auto_end);
  segment_ = 1;
  diag_.start(P_, ev_);
  recordEnergy();
}

double Simulation::step(double dt_max) {
  const bool individual = scene_.individual_steps;
  if (individual) {
    // The peaks see each particle at its own steps' ends, as global steps do (diagnostics.hpp).
    const double t0 = t_;
    block_.on_step_ends = [this, t0](double dt, const Particles& P, const Rates& r, const std::vector<uint32_t>& finished) {
      diag_.afterParticleSteps(t0 + dt, P, r, ev_, finished);
    };
  }
  const double dt = individual ? block_.cycle(P_, ev_, dt_max) : integ_.step(P_, ev_, dt_max);
  t_ += dt;
  ++steps_;
  // A step cut to land on an output time is not a collapse; with individual steps the shortest
  // particle step of the cycle is what shrinks.
  const double shortest = individual ? block_.shortestStep() : dt;
  if (individual || dt < dt_max) watch_.dt_min = std::min(watch_.dt_min, shortest);
  watch_.dt_max = std::max(watch_.dt_max, dt);
  const Rates& r = individual ? block_.lastRates() : integ_.lastRates();
  diag_.afterStep(t_, P_, r, ev_);
  double vmax = 0.0, amax = 0.0;
  bool finite = true;
  for (size_t i = 0; i < P_.size(); ++i) {
    if (!finiteState(P_, i)) finite = false;
    if (P_.body[i] != kTarget || P_.fixed[i]) continue;
    vmax = std::max(vmax, P_.v[i].norm());
    amax = std::max(amax, r.dv[i].norm());  // net acceleration, gravity included
  }
  watch_.max_speed_target = std::max(watch_.max_speed_target, vmax);
  watch_.max_accel_target = std::max(watch_.max_accel_target, amax);
  if (!finite) throw std::runtime_error(nonFiniteCulprit());
  if (!(dt > 0.0) || (shortest < dt_max && shortest < 1e-14)) throw std::runtime_error(shortestStepCulprit(r, shortest));
  return dt;
}

std::string Simulation::shortestStepCulprit(const Rates& r, double dt) const {
  size_t k = 0;
  for (size_t i = 1; i < P_.size() && i < r.dt.size(); ++i)
    if (r.dt[i] < r.dt[k]) k = i;
  const Material& m = materials_[P_.material[k]];
  const double h = cfg_.variable_h ? P_.h[k] : cfg_.h;
  const double a = r.dv[k].norm();
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "time step collapsed to %.3g s at t = %.6g s (step %ld): the shortest stable step is particle %u's "
                "(%s%s, x = %.4g, %.4g, %.4g m; |v| = %.3g m/s, |a| = %.3g m/s^2, whose limit 0.25 sqrt(h / |a|) is "
                "%.3g s; density %.3g of rho_0, pressure %.3g Pa)",
                dt, t_, steps_, P_.id[k], P_.body[k] == kProjectile ? "projectile" : "target",
                P_.fixed[k] ? ", wall" : "", P_.x[k].x(), P_.x[k].y(), P_.x[k].z(), P_.v[k].norm(), a,
                a > 0.0 ? 0.25 * std::sqrt(h / a) : 0.0, P_.rho[k] / m.referenceDensity(), m.pressure(P_.rho[k]));
  return msg;
}

std::string Simulation::nonFiniteCulprit() const {
  size_t n = 0, k = P_.size();
  for (size_t i = 0; i < P_.size(); ++i)
    if (!finiteState(P_, i)) {
      ++n;
      if (k == P_.size()) k = i;
    }
  const Material& m = materials_[P_.material[k]];
  const double h = cfg_.variable_h ? P_.h[k] : cfg_.h;
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "non-finite particle state at t = %.6g s (step %ld): %zu particle(s), the first particle %u (%s%s, "
                "x = %.4g, %.4g, %.4g m; |v| = %.3g m/s; density %.3g of rho_0; h = %.3g m)",
                t_, steps_, n, P_.id[k], P_.body[k] == kProjectile ? "projectile" : "target", P_.fixed[k] ? ", wall" : "",
                P_.x[k].x(), P_.x[k].y(), P_.x[k].z(), P_.v[k].norm(), P_.rho[k] / m.referenceDensity(), h);
  return msg;
}

void Simulation::runUntil(double t_end, bool progress) {
  Progress bar("crater", progress && isatty(2));
  const long every = scene_.run.checkpoint_steps;
  while (t_ < t_end * (1.0 - 1e-12) && !stopped()) {
    step(t_end - t_);
    if (energy_.due(t_)) recordEnergy();
    if (history_.due(t_)) craterCheck();
    if (every > 0 && steps_ % every == 0) {
      ev_.invalidate();  // the same rebuild in resumed and uninterrupted runs
      if (!checkpoint_file_.empty()) saveCheckpoint(checkpoint_file_);
    }
    bar.update(t_, scene_.run.end_time, steps_);
  }
  // A record at a segment end does not shift the regular cadence.
  if (energy_.records().empty() || energy_.records().back().t < t_) recordEnergy(true);
}

// ---- measuring ----

void Simulation::recordEnergy(bool keep_cadence) {
  energy_.record(P_, scene_.gravity, t_, keep_cadence);
  watch_.escaped_max = std::max(watch_.escaped_max, escapedParticles());
}

void Simulation::craterCheck() {
  double ke = 0.0, ke_escaped = 0.0;  // serial sums in particle order
  for (size_t i = 0; i < P_.size(); ++i)
    if (P_.body[i] == kTarget && !P_.fixed[i]) {
      const double k = 0.5 * P_.mass[i] * P_.v[i].squaredNorm();
      ke += k;
      if (outsideContainer(scene_.target, P_.x[i])) ke_escaped += k;
    }
  const double impact = energy_.impactEnergy();
  const double kinetic_fraction = impact > 0 ? ke / impact : 0.0;
  // The checks of an auto-end run measure with ev_, as they always have (so its results are
  // reproduced bit for bit). A run without it gets a throw-away evaluator: rebuilding ev_'s
  // neighbour lists at other moments would change its round-off, and so its chaotic ejecta.
  CraterMetrics c;
  SurfaceProfile profile;
  if (scene_.run.auto_end) {
    c = crater(ev_, &profile);
  } else {
    RateEvaluator measure(cfg_, materials_);
    c = crater(measure, &profile);
  }
  history_.record(t_, c, profile, kinetic_fraction, impact > 0 ? ke_escaped / impact : 0.0);
}

long Simulation::escapedParticles() const {
  long n = 0;
  for (size_t i = 0; i < P_.size(); ++i)
    if (P_.body[i] == kTarget && !P_.fixed[i] && outsideContainer(scene_.target, P_.x[i])) ++n;
  return n;
}

double Simulation::projectileMass() const {
  double m = 0.0;
  for (size_t i = 0; i < P_.size(); ++i)
    if (P_.body[i] == kProjectile) m += P_.mass[i];
  return m;
}

ProfileOptions Simulation::profileOptions() const {
  ProfileOptions o;
  o.bin = scene_.h;
  o.r_max = targetReach(scene_.target);  // a wider floor carries the heap
  // A graded target's surface is resolved at h within its graded radius only (its shells'
  // rings are farther apart than the bins beyond): the crater is measured there, and the
  // pre-impact level is that zone's (resolveScene keeps the predicted rim inside it).
  if (scene_.graded()) o.r_max = std::min(o.r_max, scene_.graded_radius);
  // A particle with fewer than a quarter of a bulk particle's neighbours is airborne.
  const double rc = scene_.support;
  const double bulk = scene_.geometry == Geometry::RZ ? M_PI * rc * rc : 4.0 / 3.0 * M_PI * rc * rc * rc;
  o.min_neighbours = int(0.25 * bulk);
  o.max_gap = 2.0 * scene_.h;
  o.rings = scene_.geometry == Geometry::RZ;
  // An impact's crater is measured on the interpolated free surface; a column released on a
  // floor keeps its deposit's particle tops (column_collapse.hpp).
  if (scene_.projectile.present) o.support = scene_.support;
  o.mirror_x = scene_.symmetry_x;
  o.mirror_y = scene_.symmetry_y;
  return o;
}

CraterMetrics Simulation::crater(RateEvaluator& ev, SurfaceProfile* final_profile) {
  Rates r;
  ev.evaluate(P_, r);
  SurfaceProfile fin = surfaceProfile(P_, ev.neighbourCounts(), profileOptions());
  CraterMetrics m = measureCrater(initial_profile_, fin);
  if (final_profile) *final_profile = fin;
  return m;
}

double Simulation::wallTime() const {
  return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - attempt_start_).count();
}

void Simulation::snapshot(const std::string& dir, int k) {
  if (scene_.run.snapshots <= 0) return;
  EosState eos;
  ev_.computeEos(P_, eos);
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%05d.vtu", k);
  writeVtu((std::filesystem::path(dir) / name).string(), P_, eos, t_);
}

}  // namespace crater
