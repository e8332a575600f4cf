#pragma once
/// @file crater_plan.hpp
/// @brief Planning a scene before running it: the crater radius that gravity-regime
/// pi-scaling predicts (MODEL.md 7), the target size it needs (MODEL.md 8), the particle count
/// and the cost. Used by `crater plan`, by "radius": "auto" and by the too-small-target check.
#include <nlohmann/json.hpp>
#include <string>

#include "scene.hpp"

namespace crater {

/// pi_R = C0 pi_2^a pi_4^b with b = mu / (3 (2 + mu)), mu = -2a / (1 + a), nu = 1/3.
struct CraterPrediction {
  bool known = false;     ///< false: no scaling for this material, no gravity, or no speed
  std::string why_unknown;
  double a = 0, mu = 0, b = 0, C0 = 0;
  std::string source;
  double rho_t = 0, m_p = 0, pi_2 = 0, pi_4 = 0;
  double radius = 0;      ///< predicted crater (rim) radius [m]
};

/// The target radius MODEL.md 8 asks for: 1.5 x the crater radius.
constexpr double kTargetOverCrater = 1.5;

/// The prediction for a parsed scene (the target radius is not used). Uses the projectile's
/// full speed, whatever its angle: the larger, safer crater for an oblique impact.
CraterPrediction predictCrater(const Scene& s);

/// The smallest target radius for the prediction, rounded up to 5 mm.
double autoTargetRadius(const CraterPrediction& p);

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
