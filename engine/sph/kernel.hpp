#pragma once
/// @file kernel.hpp
/// @brief Gaussian SPH kernel, docs/model.md section 1: W(r,h) = (1/(h sqrt(pi)))^D exp(-r^2/h^2),
/// grad_i W = -(2/h^2)(x_i - x_j) W, truncated (not renormalised) at support * h. The
/// exponential is gaussianExp (gaussian_exp.hpp), the one the pair loop uses.
#include <cmath>

#include "sph/gaussian_exp.hpp"

namespace crater {

struct GaussianKernel {
  double h;
  double support;  ///< cut-off radius in units of h (default 2)
  int dim;         ///< 3, or 2 for the r-z half plane

  GaussianKernel(double h_, double support_, int dim_) : h(h_), support(support_), dim(dim_) {
    norm_ = std::pow(1.0 / (h * std::sqrt(M_PI)), dim);
    inv_h2_ = 1.0 / (h * h);
  }
  /// The cut-off radius. On the cubic lattice of spacing h that the targets start from, the
  /// second neighbours sit exactly at 2h, the default cut-off: a strict r < 2h test would then
  /// count or drop them by round-off, and every sub-micrometre motion would switch a force
  /// worth ~10% of a nearest neighbour's on and off (measured: a 0.6 g noise floor in an
  /// unstruck target, see docs/validation.md). Ties within kTieTolerance count as inside.
  static constexpr double kTieTolerance = 0.005;
  double radius() const { return support * h * (1.0 + kTieTolerance); }
  double radius2() const { return radius() * radius(); }
  /// W at squared distance r2 (0 beyond the cut-off).
  double value(double r2) const { return r2 < radius2() ? norm_ * gaussianExp(-r2 * inv_h2_) : 0.0; }
  /// The factor F with grad_i W = F (x_i - x_j): F = -(2/h^2) W.
  double gradFactor(double W) const { return -2.0 * inv_h2_ * W; }
  double norm() const { return norm_; }
  double invH2() const { return inv_h2_; }

 private:
  double norm_, inv_h2_;
};

}  // namespace crater
