#pragma once
/// @file power_law_fit.hpp
/// @brief Weighted least squares for straight lines and power laws, with standard errors.
#include <vector>

namespace crater::analysis {

/// y = intercept + slope x, minimising sum w (y - intercept - slope x)^2.
struct LineFit {
  double intercept = 0.0, slope = 0.0;
  double se_intercept = 0.0, se_slope = 0.0;
  double cov = 0.0;         ///< covariance of intercept and slope
  double residual_rms = 0.0;///< sqrt(sum w r^2 / sum w)
  int n = 0;
};

/// The weights are relative (their scale does not matter): the covariance is scaled by the
/// residual variance sum w r^2 / (n - 2), the usual choice when the noise level is not known.
/// Needs n >= 2 distinct x (standard errors need n >= 3; they are 0 for n = 2).
LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w = {});

/// y = C x^k, fitted as log10 y = log10 C + k log10 x (points with x <= 0 or y <= 0 are refused).
struct PowerLawFit {
  double log10_coefficient = 0.0, exponent = 0.0;
  double se_log10_coefficient = 0.0, se_exponent = 0.0;
  double cov = 0.0;         ///< covariance of log10 C and k
  int n = 0;
  double coefficient() const;
  double operator()(double x) const;
};
PowerLawFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w = {});

}  // namespace crater::analysis
