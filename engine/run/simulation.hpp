#pragma once
/// @file simulation.hpp
/// @brief One impact simulation from a scene, in the order of the published algorithm: build
/// the target and let it settle, strike, step, measure, stop; then the result goes to the
/// writer (io/result_writer.hpp) and the checkpoints to their file (io/checkpoint.hpp).
#include <chrono>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "io/result_writer.hpp"
#include "io/run_result.hpp"
#include "measure/crater_history.hpp"
#include "measure/crater_profile.hpp"
#include "measure/diagnostics.hpp"
#include "measure/energy_log.hpp"
#include "measure/run_watch.hpp"
#include "scene/scene.hpp"
#include "sph/block_integrator.hpp"
#include "sph/integrator.hpp"
#include "sph/rates.hpp"

namespace crater {

struct RunOptions {
  std::string out_dir;    ///< where result.json, profile.csv, energy.csv go
  int threads = 0;        ///< 0: OpenMP default
  bool progress = true;   ///< progress line when stderr is a terminal
  /// Continue from out_dir/checkpoint.bin when it exists and belongs to the same scene.
  bool resume = false;
};

class Simulation {
 public:
  explicit Simulation(Scene scene);

  /// The whole pipeline; writes the outputs and returns the result (result.json's content).
  RunResult run(const RunOptions& o);
  /// The threads a run takes: `requested` (0: OpenMP's default), at most one per
  /// kParticlesPerThread particles. Results do not depend on it.
  int threadsFor(int requested) const;
  static constexpr double kParticlesPerThread = 1000.0;

  // ---- the stages of run(), in order (tests call them one by one) ----
  /// Build the target in its lithostatic state and let it settle under gravity with damping
  /// (docs/model.md 5), then zero velocities and internal energy. Settle time and
  /// damping rate are automatic unless the scene gives run.settle_time.
  void prepareTarget();
  /// Add the projectile (if the scene has one) and start the clock and the recorders at t = 0.
  void strike();
  /// One predictor-corrector step, at most dt_max long; then the recorders and the watch.
  double step(double dt_max);
  /// Step to `t_end`, recording the energy budget and the crater checks; every
  /// run.checkpoint_steps steps the neighbour list is rebuilt and, if a checkpoint file is set,
  /// the state is saved there.
  void runUntil(double t_end, bool progress);
  /// The crater of the current state.
  CraterMetrics crater(SurfaceProfile* final_profile = nullptr) { return crater(ev_, final_profile); }

  // ---- checkpoints ----
  /// Where runUntil saves checkpoints ("" : nowhere).
  void setCheckpointFile(std::string file) { checkpoint_file_ = std::move(file); }
  void saveCheckpoint(const std::string& file) const;
  /// false, changing nothing, when the file belongs to another scene or another engine build.
  bool loadCheckpoint(const std::string& file);

  // ---- state ----
  /// True once run.auto_end has decided that the crater stopped growing.
  bool stopped() const { return history_.stopped(); }
  /// Target particles below the surface and beyond the container now.
  long escapedParticles() const;
  const Scene& scene() const { return scene_; }
  Particles& particles() { return P_; }
  const Particles& particles() const { return P_; }
  RateEvaluator& evaluator() { return ev_; }
  const RunWatch& watch() const { return watch_; }
  void resetWatch() { watch_ = RunWatch{}; }
  const ImpactDiagnostics& diagnostics() const { return diag_; }
  const std::vector<EnergyBudget>& energyLog() const { return energy_.records(); }
  double time() const { return t_; }
  long steps() const { return steps_; }
  double settleTime() const { return settle_time_; }
  double impactEnergy() const { return energy_.impactEnergy(); }
  double projectileMass() const;
  /// Individual time steps: the particle steps taken per bin so far (empty for global steps).
  const std::vector<long>& stepsPerBin() const { return block_.steps_per_bin; }
  /// Max |E(t) - E(0)| / impact kinetic energy over the recorded budget (EnergyLog::error).
  double energyError() const { return energy_.error(); }
  /// Energy that motion drew on and the run never had (EnergyLog::deficit).
  double energyDeficit() const { return energy_.deficit(); }

 private:
  Scene scene_;
  std::vector<Material> materials_;
  SolverConfig cfg_;
  RateEvaluator ev_;
  Integrator integ_;        ///< numerics.time_steps = "global"
  BlockIntegrator block_;   ///< numerics.time_steps = "individual"
  Particles P_;
  double t_ = 0.0;
  long steps_ = 0;
  double settle_time_ = 0.0;
  double wall_internal0_ = 0.0;
  RunWatch watch_;
  ImpactDiagnostics diag_;
  EnergyLog energy_;
  CraterHistory history_;
  SurfaceProfile initial_profile_;
  int segment_ = 1;            ///< snapshot segment being run (1..snapshots, or 1)
  double wall_before_ = 0.0;   ///< wall time of earlier attempts (resumed runs) [s]
  double settle_wall_ = 0.0;   ///< wall time of the settling [s]
  int attempts_ = 1;           ///< engine processes this run has taken (1 + resumes)
  std::string checkpoint_file_;
  std::chrono::steady_clock::time_point attempt_start_ = std::chrono::steady_clock::now();
  std::string scene_key_;      ///< canonical scene text, identifies a checkpoint's scene

  void settle();
  /// What a collapsed step says: the particle with the shortest stable step and its state.
  std::string shortestStepCulprit(const Rates& r, double dt) const;
  /// What a non-finite state says: how many particles, and the first one's state and place.
  std::string nonFiniteCulprit() const;
  void recordEnergy(bool keep_cadence = false);
  /// The check of every end_time / 100: the crater so far and, with run.auto_end, the rule.
  void craterCheck();
  ProfileOptions profileOptions() const;
  /// Crater of the current state, with neighbour counts from `ev`.
  CraterMetrics crater(RateEvaluator& ev, SurfaceProfile* final_profile);
  double wallTime() const;
  /// The snapshot of segment k, when the scene asks for snapshots.
  void snapshot(const std::string& dir, int k);
  // simulation_result.cpp
  RunResult makeResult(const CraterMetrics& cm, const SurfaceProfile& fin, double wall) const;
  ScalingResult scalingOf(const RunResult& res) const;
  NamedTables outputTables(const SurfaceProfile& final_profile) const;
  // simulation_checkpoint.cpp
  void saveState(BinaryWriter& w) const;
  void loadState(BinaryReader& r);
};

}  // namespace crater
