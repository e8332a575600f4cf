#include "run/simulation.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "util/binary_io.hpp"
#include "util/config_reader.hpp"
#include "run/progress.hpp"
#include "scene/setup.hpp"
#include "version.hpp"
#include "io/vtk_writer.hpp"

namespace crater {

namespace {
std::vector<Material> runMaterials(const Scene& s) {
  std::vector<Material> m{s.targetMaterial()};
  m.push_back(s.projectile.present ? s.projectileMaterial() : s.library.resolve("polycarbonate", "projectile.material"));
  return m;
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

double Simulation::energyInterval() const {
  return scene_.run.energy_interval > 0 ? scene_.run.energy_interval : scene_.run.end_time / 500.0;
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

void Simulation::prepareTarget() {
  P_ = Particles{};
  buildTarget(scene_, materials_[kTargetMaterial], P_);
  if (P_.size() == 0) throw SceneError("target: no particle inside the target at this resolution");
  // Settling: damped relaxation of the discretised lithostatic state to the SPH equilibrium.
  // The damping rate is ~ twice the lowest compressional eigenfrequency pi c / (2 D) of the
  // column (critical damping), with c the bulk sound speed at mid depth; 30 e-folds of it.
  const auto& g = materials_[kTargetMaterial].granular;
  const double depth = scene_.target.shape == TargetShape::Hemisphere ? scene_.target.radius : scene_.target.depth;
  const double p_mid = std::max(g.rho0() * scene_.gravity * 0.5 * depth, 1.0);
  const double c_mid = g.bulk_sound_speed(p_mid, g.density(p_mid));
  const double rate = M_PI * c_mid / depth;
  settle_time_ = scene_.run.settle_time >= 0.0 ? scene_.run.settle_time : (scene_.gravity > 0 ? 30.0 / rate : 0.0);
  if (settle_time_ > 0.0) {
    SolverConfig damped = cfg_;
    damped.damping_rate = rate;
    RateEvaluator ev(damped, materials_);
    Integrator integ;
    double t = 0.0;
    while (t < settle_time_ * (1.0 - 1e-12)) t += integ.step(P_, ev, settle_time_ - t);
  }
  for (size_t i = 0; i < P_.size(); ++i) {
    P_.v[i].setZero();
    P_.u[i] = 0.0;
    P_.u_viscous[i] = 0.0;
    P_.u_deviatoric[i] = 0.0;
  }
  Rates r;
  ev_.evaluate(P_, r);
  initial_profile_ = surfaceProfile(P_, ev_.neighbourCounts(), profileOptions());
  t_ = 0.0;
  steps_ = 0;
}

void Simulation::strike() {
  if (scene_.projectile.present) buildProjectile(scene_, materials_[kProjectileMaterial], P_);
  impact_energy_ = 0.0;
  for (size_t i = 0; i < P_.size(); ++i)
    if (P_.body[i] == kProjectile) impact_energy_ += 0.5 * P_.mass[i] * P_.v[i].squaredNorm();
  wall_internal0_ = 0.0;
  for (size_t i = 0; i < P_.size(); ++i)
    if (P_.fixed[i]) wall_internal0_ += P_.mass[i] * P_.u[i];
  stored_energy0_ = storedElasticEnergy(P_, materials_);
  t_ = 0.0;
  steps_ = 0;
  energy_.clear();
  history_.clear();
  next_energy_ = 0.0;
  segment_ = 1;
  auto_ = AutoEnd{};
  auto_.next_check = scene_.run.end_time / 100.0;
  diag_.start(P_, ev_);
  recordEnergy();
}

void Simulation::recordEnergy() {
  energy_.push_back(energyBudget(P_, scene_.gravity, t_, wall_internal0_));
  next_energy_ += energyInterval();
  watch_.escaped_max = std::max(watch_.escaped_max, escapedParticles());
}

double Simulation::step(double dt_max) {
  const double dt = integ_.step(P_, ev_, dt_max);
  t_ += dt;
  ++steps_;
  if (dt < dt_max) watch_.dt_min = std::min(watch_.dt_min, dt);  // a step cut to land on an output time is not a collapse
  watch_.dt_max = std::max(watch_.dt_max, dt);
  const Rates& r = integ_.lastRates();
  diag_.afterStep(t_, P_, r, ev_);
  double vmax = 0.0, amax = 0.0;
  bool finite = true;
  for (size_t i = 0; i < P_.size(); ++i) {
    if (!std::isfinite(P_.x[i].squaredNorm() + P_.v[i].squaredNorm() + P_.rho[i])) finite = false;
    if (P_.body[i] != kTarget || P_.fixed[i]) continue;
    vmax = std::max(vmax, P_.v[i].norm());
    amax = std::max(amax, r.dv[i].norm());  // net acceleration, gravity included
  }
  watch_.max_speed_target = std::max(watch_.max_speed_target, vmax);
  watch_.max_accel_target = std::max(watch_.max_accel_target, amax);
  if (!finite) {
    throw std::runtime_error("non-finite particle state at t = " + std::to_string(t_) + " s (step " +
                             std::to_string(steps_) + ")");
  }
  if (!(dt > 0.0) || (dt < dt_max && dt < 1e-14)) throw std::runtime_error("time step collapsed to " + std::to_string(dt) + " s");
  return dt;
}

void Simulation::runUntil(double t_end, bool progress) {
  Progress bar("crater", progress && isatty(2));
  const long every = scene_.run.checkpoint_steps;
  while (t_ < t_end * (1.0 - 1e-12) && !auto_.stopped) {
    step(t_end - t_);
    if (t_ >= next_energy_) recordEnergy();
    if (t_ >= auto_.next_check) craterCheck();
    if (every > 0 && steps_ % every == 0) {
      ev_.invalidate();  // the same rebuild in resumed and uninterrupted runs
      if (!checkpoint_file_.empty()) saveCheckpoint(checkpoint_file_);
    }
    bar.update(t_, scene_.run.end_time, steps_);
  }
  if (energy_.empty() || energy_.back().t < t_) {
    const double keep = next_energy_;
    recordEnergy();
    next_energy_ = keep;  // a record at a segment end does not shift the regular cadence
  }
}

void Simulation::craterCheck() {
  auto_.next_check += scene_.run.end_time / 100.0;
  double ke = 0.0;  // serial sum in particle order
  for (size_t i = 0; i < P_.size(); ++i)
    if (P_.body[i] == kTarget && !P_.fixed[i]) ke += 0.5 * P_.mass[i] * P_.v[i].squaredNorm();
  const double kinetic_fraction = impact_energy_ > 0 ? ke / impact_energy_ : 0.0;
  // The checks of an auto-end run measure with ev_, as they always have (so its results are
  // reproduced bit for bit). A run without it gets a throw-away evaluator: rebuilding ev_'s
  // neighbour lists at other moments would change its round-off, and so its chaotic ejecta.
  CraterMetrics c;
  if (scene_.run.auto_end) {
    c = crater(ev_, nullptr);
  } else {
    RateEvaluator measure(cfg_, materials_);
    c = crater(measure, nullptr);
  }
  const double R = c.found ? c.rim_radius : 0.0, d = c.found ? c.depth : 0.0;
  history_.push_back({t_, R, d, c.found ? c.rim_height : 0.0, c.found ? 1.0 : 0.0, kinetic_fraction});
  if (!scene_.run.auto_end) return;
  auto_.kinetic_fraction = kinetic_fraction;
  // Against the values at the start of the current window, so that slow growth accumulates.
  const bool same = auto_.last_R >= 0.0 && std::abs(R - auto_.last_R) <= 0.5 * scene_.h &&
                    std::abs(d - auto_.last_d) <= 0.5 * scene_.h;
  if (same) {
    ++auto_.stable;
  } else {
    auto_.stable = 0;
    auto_.last_R = R;
    auto_.last_d = d;
  }
  if (auto_.kinetic_fraction < kKineticFraction && auto_.stable >= kStableChecks) auto_.stopped = true;
}

// ---- checkpoints ----
namespace {
constexpr char kCheckpointMagic[8] = {'C', 'R', 'T', 'R', 'C', 'K', 'P', '1'};
}

void Simulation::saveCheckpoint(const std::string& file) const {
  std::ostringstream buf(std::ios::binary);
  BinaryWriter w(buf);
  buf.write(kCheckpointMagic, 8);
  w.put(std::string(kCommit));
  w.put(scene_key_);
  w.put(t_); w.put(steps_); w.put(settle_time_); w.put(impact_energy_); w.put(wall_internal0_); w.put(stored_energy0_);
  w.put(next_energy_); w.put(segment_); w.put(settle_wall_); w.put(attempts_);
  w.put(wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - attempt_start_).count());
  w.put(watch_);
  w.put(auto_);
  w.put(energy_);
  w.put(history_);
  w.put(initial_profile_.bin); w.put(initial_profile_.r); w.put(initial_profile_.z);
  P_.forEachField([&](size_t, const auto& a) { w.put(a); });
  diag_.save(w);
  w.put(uint64_t(0x454e44434b50ULL));  // end marker
  writeFileAtomic(file, buf.str());
}

bool Simulation::loadCheckpoint(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  char magic[8];
  in.read(magic, 8);
  if (!in || !std::equal(magic, magic + 8, kCheckpointMagic)) return false;
  BinaryReader r(in);
  std::string commit, key;
  r.get(commit);
  r.get(key);
  if (commit != kCommit || key != scene_key_) return false;
  r.get(t_); r.get(steps_); r.get(settle_time_); r.get(impact_energy_); r.get(wall_internal0_); r.get(stored_energy0_);
  r.get(next_energy_); r.get(segment_); r.get(settle_wall_); r.get(attempts_); r.get(wall_before_);
  r.get(watch_);
  r.get(auto_);
  r.get(energy_);
  r.get(history_);
  r.get(initial_profile_.bin); r.get(initial_profile_.r); r.get(initial_profile_.z);
  Particles P;
  P.forEachField([&](size_t, auto& a) { r.get(a); });
  ImpactDiagnostics diag = diag_;
  diag.load(r);
  uint64_t end = 0;
  r.get(end);
  if (end != 0x454e44434b50ULL) throw std::runtime_error("checkpoint " + file + ": corrupt (no end marker)");
  P_ = std::move(P);
  diag_ = std::move(diag);
  ev_.invalidate();
  ++attempts_;
  return true;
}

double Simulation::energyError() const {
  if (energy_.empty() || impact_energy_ <= 0.0) return 0.0;
  const double e0 = energy_.front().total();
  double err = 0.0;
  for (const auto& e : energy_) err = std::max(err, std::abs(e.total() - e0));
  return err / impact_energy_;
}

double Simulation::energyDeficit() const {
  if (impact_energy_ <= 0.0) return 0.0;
  double deficit = 0.0;
  for (const auto& e : energy_) deficit = std::max(deficit, -(e.internal + e.boundary_work) - stored_energy0_);
  return deficit / impact_energy_;
}

ProfileOptions Simulation::profileOptions() const {
  ProfileOptions o;
  o.bin = scene_.h;
  o.r_max = scene_.target.radius;
  // A particle with fewer than a quarter of a bulk particle's neighbours is airborne.
  const double rc = scene_.support;
  const double bulk = scene_.geometry == Geometry::RZ ? M_PI * rc * rc : 4.0 / 3.0 * M_PI * rc * rc * rc;
  o.min_neighbours = int(0.25 * bulk);
  o.max_gap = 2.0 * scene_.h;
  o.rings = scene_.geometry == Geometry::RZ;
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

nlohmann::json Simulation::run(const RunOptions& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  attempt_start_ = std::chrono::steady_clock::now();
  const std::filesystem::path out(o.out_dir);
  std::filesystem::create_directories(out);
  const std::string ckpt = (out / "checkpoint.bin").string();

  const int nsnap = scene_.run.snapshots;
  EosState eos;
  auto snapshot = [&](int k) {
    ev_.computeEos(P_, eos);
    char name[64];
    std::snprintf(name, sizeof name, "snapshot_%05d.vtu", k);
    writeVtu((out / name).string(), P_, eos, t_);
  };

  bool resumed = o.resume && std::filesystem::exists(ckpt) && loadCheckpoint(ckpt);
  if (!resumed) {
    wall_before_ = 0.0;
    attempts_ = 1;
    prepareTarget();
    settle_wall_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - attempt_start_).count();
    strike();
    resetWatch();
    if (nsnap > 0) snapshot(0);
    ev_.invalidate();  // step 0 is a checkpoint boundary too
    if (scene_.run.checkpoint_steps > 0) saveCheckpoint(ckpt);
  }
  if (scene_.run.checkpoint_steps > 0) setCheckpointFile(ckpt);

  const double t_end = scene_.run.end_time;
  const int segments = std::max(nsnap, 1);
  for (; segment_ <= segments && !auto_.stopped; ++segment_) {
    runUntil(t_end * segment_ / segments, o.progress);
    if (nsnap > 0) snapshot(segment_);
  }
  segment_ = segments;
  setCheckpointFile("");
  const double wall =
      wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - attempt_start_).count();
  const double settle_wall = settle_wall_;

  SurfaceProfile fin;
  const CraterMetrics cm = crater(&fin);

  // ---- outputs ----
  std::ostringstream prof;
  prof << "r_m,z_surface_m,z_initial_m\n";
  prof.precision(9);
  for (size_t b = 0; b < fin.r.size(); ++b)
    prof << fin.r[b] << ',' << fin.z[b] << ',' << (b < initial_profile_.z.size() ? initial_profile_.z[b] : NAN) << '\n';
  writeFileAtomic((std::filesystem::path(o.out_dir) / "profile.csv").string(), prof.str());
  std::ostringstream en;
  en.precision(12);
  en << "t_s,kinetic_J,internal_J,gravitational_J,boundary_work_J,total_J,projectile_kinetic_J,viscous_heat_J,"
        "deviatoric_work_J\n";
  for (const auto& e : energy_)
    en << e.t << ',' << e.kinetic << ',' << e.internal << ',' << e.gravitational << ',' << e.boundary_work << ','
       << e.total() << ',' << e.projectile_kinetic << ',' << e.viscous_heat << ',' << e.deviatoric_work << '\n';
  writeFileAtomic((std::filesystem::path(o.out_dir) / "energy.csv").string(), en.str());

  // The crater as it formed: R_rim, d_c and the target's kinetic energy every end_time / 100
  // (the automatic end's data), to see when and how it stopped growing.
  std::ostringstream hist;
  hist << "t_s,rim_radius_m,depth_m,rim_height_m,rim_found,target_kinetic_fraction\n";
  hist.precision(9);
  for (const auto& c : history_)
    hist << c.t << ',' << c.rim_radius << ',' << c.depth << ',' << c.rim_height << ',' << int(c.rim_found) << ','
         << c.kinetic_fraction << '\n';
  writeFileAtomic((out / "crater_history.csv").string(), hist.str());

  size_t moving = 0, fixed = 0, proj = 0;
  for (size_t i = 0; i < P_.size(); ++i) {
    if (P_.fixed[i]) ++fixed; else ++moving;
    if (P_.body[i] == kProjectile) ++proj;
  }
  nlohmann::json res;
  res["engine"] = {{"version", kVersion}, {"commit", kCommit}};
  res["scene"] = scene_.resolved();
  res["crater"] = {{"rim_radius_m", cm.rim_radius}, {"depth_m", cm.depth}, {"rim_height_m", cm.rim_height},
                   {"floor_m", cm.floor_z}, {"rim_found", cm.found}, {"apparent_found", cm.apparent_found},
                   {"apparent_radius_m", cm.apparent_radius}, {"apparent_volume_m3", cm.apparent_volume}};
  if (scene_.geometry == Geometry::ThreeD) {
    double level = 0.0;
    int cnt = 0;
    for (double z : initial_profile_.z)
      if (std::isfinite(z)) { level += z; ++cnt; }
    const CraterPlanform pf =
        measurePlanform(P_, ev_.neighbourCounts(), profileOptions(), cnt ? level / cnt : 0.0, scene_.symmetry_x, scene_.symmetry_y);
    res["crater"]["planform"] = {{"found", pf.found}, {"downrange_m", pf.downrange}, {"crossrange_m", pf.crossrange},
                                 {"x_min_m", pf.x_min}, {"x_max_m", pf.x_max}, {"cells", pf.cells},
                                 {"elongation", pf.crossrange > 0 ? pf.downrange / pf.crossrange : 0.0}};
  }
  // The whole body's mass and energy (a quarter target carries a quarter of them); the energy
  // budget (energy.csv, run.energy_error) is of the modelled part.
  const double fraction = scene_.modelledFraction();
  res["projectile"] = {{"mass_kg", projectileMass() / fraction},
                       {"particles", proj},
                       {"impact_energy_J", impact_energy_ / fraction},
                       {"modelled_fraction", fraction}};
  res["run"] = {{"particles", P_.size()},
                {"moving_particles", moving},
                {"wall_particles", fixed},
                {"wall_thickness_m", wallThickness(scene_)},
                {"steps", steps_},
                {"wall_s", wall},
                {"settle_wall_s", settle_wall},
                {"settle_time_s", settle_time_},
                {"t_end_s", t_},
                {"stop_reason", auto_.stopped ? "crater_stopped_growing" : "end_time"},
                {"auto_end", {{"enabled", scene_.run.auto_end},
                              {"rule", "R_rim and d_c within h/2 of their values at the start of a window of 10 checks "
                                       "(end_time/100 apart), and target kinetic energy < 5% of the impact energy"},
                              {"kinetic_fraction_last", auto_.kinetic_fraction},
                              {"stable_checks", auto_.stable}}},
                {"resumed", attempts_ > 1},
                {"engine_processes", attempts_},
                {"escaped_particles", escapedParticles()},
                {"escaped_particles_max", watch_.escaped_max},
                {"energy_error", energyError()},
                {"stored_elastic_energy_fraction", impact_energy_ > 0 ? stored_energy0_ / impact_energy_ : 0.0},
                {"internal_energy_deficit", energyDeficit()},
                {"dt_min_s", watch_.dt_min},
                {"dt_max_s", watch_.dt_max},
                {"max_target_speed_m_s", watch_.max_speed_target},
                {"threads", omp_get_max_threads()},
                {"particle_steps_per_s", wall > settle_wall ? double(P_.size()) * steps_ / (wall - settle_wall) : 0.0}};
  // Where the impact energy is at the end (energy.csv's last row, as fractions of the impact
  // energy): the internal energy and its viscous and deviatoric parts (the rest is pressure work).
  const EnergyBudget& last = energy_.back();
  const double e_imp = impact_energy_ > 0.0 ? impact_energy_ : 1.0;
  res["energy"] = {{"kinetic_fraction", last.kinetic / e_imp},
                   {"internal_fraction", last.internal / e_imp},
                   {"viscous_heat_fraction", last.viscous_heat / e_imp},
                   {"deviatoric_work_fraction", last.deviatoric_work / e_imp}};
  res["diagnostics"] = diag_.finish(cm, out.string());
  writeFileAtomic((out / "result.json").string(), res.dump(2) + "\n");
  std::filesystem::remove(ckpt);  // the result is final; the checkpoint is no longer needed
  return res;
}

}  // namespace crater
