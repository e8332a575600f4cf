#pragma once
/// @file yield.hpp
/// @brief Radial-return yield of the deviatoric stress, docs/model.md section 2:
/// Drucker-Prager Y = min(Y0 + f p, Ymax) for sand, von Mises (constant Y) for the projectile.
#include <Eigen/Core>
#include <cmath>

namespace crater {

/// J2 = (1/2) S:S of a deviatoric tensor.
inline double secondInvariant(const Eigen::Matrix3d& S) { return 0.5 * S.cwiseProduct(S).sum(); }

/// @brief Scale S back to the yield surface: S <- S * min(Y/sqrt(J2), 1).
inline void radialReturn(Eigen::Matrix3d& S, double Y) {
  const double J2 = secondInvariant(S);
  if (Y <= 0.0) { S.setZero(); return; }
  if (J2 > Y * Y) S *= Y / std::sqrt(J2);
}

struct DruckerPrager {
  double f;           ///< friction coefficient [-]
  double Y0 = 0.0;    ///< cohesion [Pa]
  double Ymax = 1e10; ///< cap [Pa]
  double strength(double p) const { return std::fmin(Y0 + f * std::fmax(p, 0.0), Ymax); }
  /// f from the angle of repose theta: f = 2 sqrt(2) sin(theta) / (3 - sin(theta)).
  static double frictionFromRepose(double theta_rad) {
    const double s = std::sin(theta_rad);
    return 2.0 * std::sqrt(2.0) * s / (3.0 - s);
  }
};

struct VonMises {
  double Y;  ///< yield strength [Pa]
  double strength(double) const { return Y; }
};

}  // namespace crater
