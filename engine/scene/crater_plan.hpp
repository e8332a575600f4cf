#pragma once
/// @file crater_plan.hpp
/// @brief Planning a scene before running it (`crater plan`): the predicted crater and the
/// target-size check (crater_prediction.hpp), the particle count and the cost, and the other
/// models of the same scene.
#include <nlohmann/json.hpp>
#include <string>

#include "scene/crater_prediction.hpp"

namespace crater {

/// How the scene is modelled: "rz", "3d full", "3d half (symmetry.y)", "3d quarter", ...
std::string modelName(const Scene& s);
/// The other ways to model the same scene and what each costs: rz and the 3d quarter for a
/// vertical impact on a round target, the half through the plane of incidence for an oblique
/// one, the full 3d target; each with its particle count, its wall-time bound, the --set
/// options that select it and how its result compares (measured, docs/validation.md).
nlohmann::json alternatives(const Scene& s);

/// The automatic end's settling, as a fraction of run.end_time: AutoEndRule's kSettleChecks
/// checks, end_time / 100 apart (measure/crater_history.hpp; test_crater_plan holds them equal).
constexpr double kPlanSettleFraction = 0.1;

/// What a run is expected to cost, beside the bound: to the automatic end the crater scaling
/// predicts (run.end_time without one), at the measured cost of this build.
struct ExpectedCost {
  double end_s = 0.0;        ///< the expected stop [s]
  double formed_s = 0.0;     ///< when the crater is expected to have formed [s]; 0: not predicted
  double seconds_per_particle_step = 0.0;  ///< one core's, for the geometry
  double two_thread_speedup = 1.0;         ///< one run on 2 threads against 1, measured
  double wall_one_core_s = 0.0;
};
/// The expected cost of scene s with prediction p, whose run takes particle_steps_per_s_of_sim
/// particle-steps per simulated second.
ExpectedCost expectedCost(const Scene& s, const CraterPrediction& p, double particle_steps_per_s_of_sim);

/// Everything `crater plan` prints, as JSON: prediction, checks, particles, time step, cost,
/// and the alternatives.
nlohmann::json planScene(const Scene& s);
/// A duration as a person reads it: "45 s", "4.6 min", "1.4 h".
std::string describeDuration(double seconds);
/// The plan as a few lines of text.
std::string describePlan(const nlohmann::json& plan);

}  // namespace crater
