#pragma once
/// @file crater_prediction.hpp
/// @brief The crater radius that gravity-regime pi-scaling predicts for a scene (docs/model.md 7) and
/// the target size it needs (docs/model.md 8). Used by "radius": "auto", by the too-small-target
/// check and by `crater plan`; never by the solver.
#include <string>

#include "scene/scene.hpp"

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

/// The target radius docs/model.md 8 asks for: 1.5 x the crater radius.
constexpr double kTargetOverCrater = 1.5;

/// The prediction for a parsed scene (the target radius is not used). Uses the projectile's
/// full speed, whatever its angle: the larger, safer crater for an oblique impact.
CraterPrediction predictCrater(const Scene& s);

/// The smallest target radius for the prediction, rounded up to 5 mm.
double autoTargetRadius(const CraterPrediction& p);

}  // namespace crater
