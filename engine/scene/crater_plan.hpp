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

/// Everything `crater plan` prints, as JSON: prediction, checks, particles, time step, cost,
/// and the alternatives.
nlohmann::json planScene(const Scene& s);
/// The plan as a few lines of text.
std::string describePlan(const nlohmann::json& plan);

}  // namespace crater
