#pragma once
/// @file run_result.hpp
/// @brief The one definition of a run's result: what `crater run` writes to result.json, what
/// the sweep ingests and what its reports read. Typed, with to/from JSON; reading an older
/// result leaves what it lacks at its default (NaN for numbers).
#include <cmath>
#include <string>
#include <utility>
#include <vector>
#include <nlohmann/json.hpp>

#include "measure/column_collapse.hpp"
#include "measure/crater_history.hpp"
#include "measure/crater_profile.hpp"
#include "measure/diagnostics.hpp"

namespace crater {

constexpr double kMissing = NAN;

struct ProjectileResult {
  double mass_kg = kMissing;           ///< the whole body's nominal rho V (also for a quarter)
  size_t particles = 0;
  double impact_energy_J = kMissing;   ///< the whole body's
  double modelled_fraction = kMissing; ///< 1, 1/2 or 1/4 (rz and full 3d: 1)
};

struct AutoEndResult {
  bool enabled = false;
  std::string rule;
  double kinetic_fraction_last = kMissing;
  int stable_checks = 0;
  double formed_s = kMissing;  ///< when the apparent crater formed (the rule's first step)
};

struct RunInfo {
  size_t particles = 0, moving_particles = 0, wall_particles = 0;
  double wall_thickness_m = kMissing;
  long steps = 0;
  double wall_s = kMissing, settle_wall_s = kMissing, settle_time_s = kMissing, t_end_s = kMissing;
  std::string stop_reason;  ///< crater_stopped_growing | end_time
  AutoEndResult auto_end;
  bool resumed = false;
  int engine_processes = 1;
  long escaped_particles = 0, escaped_particles_max = 0;
  double energy_error = kMissing, stored_elastic_energy_fraction = kMissing, internal_energy_deficit = kMissing;
  double dt_min_s = kMissing, dt_max_s = kMissing, max_target_speed_m_s = kMissing;
  int threads = 0;
  double particle_steps_per_s = kMissing;
  std::string host;        ///< the machine that finished the run
  /// numerics.time_steps = "individual": particle steps taken per bin (bin k: the cycle / 2^k)
  /// and the rate evaluations counted in particles; empty and 0 for global steps.
  std::vector<long> steps_per_bin;
  double particle_evaluations = 0.0;
  bool suspect = false;    ///< RunResult::warnings() is not empty
  std::vector<std::string> warnings;
};

/// Where the energy is at the end, as fractions of the energy the run was given: the impact
/// energy, or for a column released without projectile the potential energy it released
/// (`of` names which; with neither, the fractions are missing).
struct EnergyFractions {
  double kinetic = kMissing, internal = kMissing, viscous_heat = kMissing, deviatoric_work = kMissing;
  double projectile_viscous_heat = kMissing;  ///< the projectile's part of viscous_heat
  double boundary_work = kMissing;            ///< taken up by the fixed wall or floor
  std::string of;                             ///< "impact energy", "released potential energy" or ""
};

/// The pi groups of the run's crater (docs/model.md 7), computed where the material
/// laws are known, so that a report needs no material library (a scene's own "materials" count).
struct ScalingResult {
  bool known = false;                    ///< false for an unstruck target
  std::string material;                  ///< the target material's library name
  double target_density = kMissing;      ///< rho_t: reference density rho_0 at the target's porosity [kg/m^3]
  double projectile_density = kMissing;  ///< rho_p [kg/m^3]
  double pi_2 = kMissing, pi_4 = kMissing;
  double pi_R = kMissing;                ///< of R_rim, when a rim was found
  double pi_R_apparent = kMissing;       ///< of the apparent radius, when found
  double experiment_a = kMissing;        ///< the material's laboratory exponent a, where its entry has one
};

struct RunResult {
  std::string engine_version, engine_commit;
  nlohmann::json scene;        ///< the resolved scene (Scene::resolved)
  CraterMetrics crater;
  CraterDrift drift;           ///< the crater's change over the last window of checks
  bool has_planform = false;   ///< 3d runs
  CraterPlanform planform;
  ProjectileResult projectile;
  RunInfo run;
  EnergyFractions energy;
  ScalingResult scaling;
  bool has_diagnostics = false;
  DiagnosticsResult diagnostics;
  bool has_collapse = false;   ///< a column on a floor, no projectile
  ColumnCollapseResult collapse;

  nlohmann::json toJson() const;
  static RunResult fromJson(const nlohmann::json& j);
  /// Every number of the result (booleans as 0/1) by its dotted path in result.json, in a
  /// fixed order: the metrics the sweep stores.
  std::vector<std::pair<std::string, double>> metrics() const;
  /// Motion drew on energy the run never had, beyond what the budget's own error can hide: an
  /// instability, not physics (EnergyLog::deficit).
  bool drewOnMissingEnergy() const { return run.internal_energy_deficit > run.energy_error; }
  /// Why this result should not be trusted ("" each: none): the energy budget off by more than
  /// kEnergyErrorLimit of the impact energy, or motion that drew on missing energy. The one
  /// place these rules live: the engine writes them into result.json (run.warnings, run.suspect),
  /// `crater run` prints them, the sweep sets such points apart.
  std::vector<std::string> warnings() const;
  static constexpr double kEnergyErrorLimit = 0.05;
};

}  // namespace crater
