#pragma once
/// @file simulation.hpp
/// @brief One impact simulation from a scene: build, settle, strike, run, measure, write.
#include <chrono>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "measure/crater_profile.hpp"
#include "measure/diagnostics.hpp"
#include "measure/energy.hpp"
#include "sph/integrator.hpp"
#include "sph/rates.hpp"
#include "scene/scene.hpp"

namespace crater {

struct RunOptions {
  std::string out_dir;    ///< where result.json, profile.csv, energy.csv go
  int threads = 0;        ///< 0: OpenMP default
  bool progress = true;   ///< progress line when stderr is a terminal
  /// Continue from out_dir/checkpoint.bin when it exists and belongs to the same scene.
  bool resume = false;
};

/// One check of the forming crater, every end_time / 100 (crater_history.csv): what the automatic
/// end decides on, recorded whether or not it is enabled.
struct CraterSample {
  double t = 0.0;
  double rim_radius = 0.0, depth = 0.0, rim_height = 0.0;  ///< [m]; 0 while no rim is found
  double rim_found = 0.0;                                  ///< 1 or 0 (a double: no padding in checkpoints)
  double kinetic_fraction = 0.0;  ///< target kinetic energy / impact energy
};

/// Extremes over the run, for stability checks.
struct RunWatch {
  double max_speed_target = 0.0;  ///< over moving target particles [m/s]
  double max_accel_target = 0.0;  ///< [m/s^2]
  double dt_min = 1e30, dt_max = 0.0;
  long escaped_max = 0;            ///< most target particles outside the container at a record
};

class Simulation {
 public:
  explicit Simulation(Scene scene);

  /// Build the target in its lithostatic state and let it settle under gravity with damping
  /// (MODEL.md 5), then zero velocities and internal energy. Settle time and damping rate are
  /// automatic unless the scene gives run.settle_time.
  void prepareTarget();
  /// Add the projectile (if the scene has one) and start the clock at t = 0.
  void strike();
  /// One predictor-corrector step, at most dt_max long; updates the watch and the clock.
  double step(double dt_max);
  /// Run from the current time to `t_end`, recording the energy budget; every
  /// run.checkpoint_steps steps the neighbour list is rebuilt and, if a checkpoint file is set,
  /// the state is saved there.
  void runUntil(double t_end, bool progress);
  /// True once run.auto_end has decided that the crater stopped growing.
  bool stopped() const { return auto_.stopped; }
  /// Where runUntil saves checkpoints ("" : nowhere).
  void setCheckpointFile(std::string file) { checkpoint_file_ = std::move(file); }
  /// Save the whole run state (atomically) / restore it. load returns false, changing nothing,
  /// when the file belongs to another scene or another engine build.
  void saveCheckpoint(const std::string& file) const;
  bool loadCheckpoint(const std::string& file);
  /// Target particles below the surface and beyond the container now.
  long escapedParticles() const;
  /// The whole pipeline; writes the outputs and returns result.json's content.
  nlohmann::json run(const RunOptions& o);

  /// Crater of the current state.
  CraterMetrics crater(SurfaceProfile* final_profile = nullptr) { return crater(ev_, final_profile); }

  const Scene& scene() const { return scene_; }
  Particles& particles() { return P_; }
  RateEvaluator& evaluator() { return ev_; }
  const RunWatch& watch() const { return watch_; }
  const ImpactDiagnostics& diagnostics() const { return diag_; }
  const std::vector<EnergyBudget>& energyLog() const { return energy_; }
  double time() const { return t_; }
  long steps() const { return steps_; }
  double settleTime() const { return settle_time_; }
  double impactEnergy() const { return impact_energy_; }
  double projectileMass() const;
  /// Max |E(t) - E(0)| / impact kinetic energy over the recorded budget.
  double energyError() const;
  /// How far motion drew on energy the run never had: the largest, over the recorded budget, of
  /// -(U + W) - E_stored (internal energy of the moving particles plus the wall's take, below
  /// minus the elastic energy stored at the strike), over the impact energy; 0 when it never
  /// went below. The kinetic energy can then exceed the impact energy plus what gravity
  /// released: a numerical instability, not physics (docs/validation.md, oblique impact).
  double energyDeficit() const;
  void resetWatch() { watch_ = RunWatch{}; }

 private:
  Scene scene_;
  std::vector<Material> materials_;
  SolverConfig cfg_;
  RateEvaluator ev_;
  Integrator integ_;
  Particles P_;
  double t_ = 0.0;
  long steps_ = 0;
  double settle_time_ = 0.0;
  double impact_energy_ = 0.0;
  double wall_internal0_ = 0.0;
  double stored_energy0_ = 0.0;  ///< elastic energy of the moving particles at the strike [J]
  RunWatch watch_;
  ImpactDiagnostics diag_;
  std::vector<EnergyBudget> energy_;
  std::vector<CraterSample> history_;
  double next_energy_ = 0.0;   ///< time of the next energy record
  /// Automatic end (run.auto_end): every end_time / 100 the rim radius, the crater depth and the
  /// target's kinetic energy are checked; the run stops once R_rim and d_c have each stayed
  /// within h/2 of their values at the start of a window of kStableChecks checks (a tenth of end_time)
  /// and the kinetic energy is below kKineticFraction of the impact energy. (Elastic ringing in
  /// the container keeps a few percent of the impact energy moving long after the crater is
  /// done: measured 2.5% at 0.3 s in the 6 cm quick target, so a stricter energy test never ends.)
  struct AutoEnd {
    double next_check = 0.0, last_R = -1.0, last_d = -1.0, kinetic_fraction = 1.0;  ///< last_*: window start
    int stable = 0;
    bool stopped = false;
  } auto_;
  static constexpr double kKineticFraction = 0.05;
  static constexpr int kStableChecks = 10;
  /// The check of every end_time / 100: records a CraterSample and, with run.auto_end, decides
  /// whether the crater stopped growing.
  void craterCheck();
  int segment_ = 1;            ///< snapshot segment being run (1..snapshots, or 1)
  double wall_before_ = 0.0;   ///< wall time of earlier attempts (resumed runs) [s]
  double settle_wall_ = 0.0;   ///< wall time of the settling [s]
  int attempts_ = 1;           ///< engine processes this run has taken (1 + resumes)
  std::string checkpoint_file_;
  std::chrono::steady_clock::time_point attempt_start_ = std::chrono::steady_clock::now();
  std::string scene_key_;      ///< canonical scene text, identifies a checkpoint's scene
  double energyInterval() const;
  SurfaceProfile initial_profile_;
  ProfileOptions profileOptions() const;
  /// Crater of the current state, with neighbour counts from `ev`.
  CraterMetrics crater(RateEvaluator& ev, SurfaceProfile* final_profile);
  void recordEnergy();
};

}  // namespace crater
