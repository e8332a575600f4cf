#pragma once
/// @file pi_scaling.hpp
/// @brief Pi-scaling in the gravity regime and the analytic estimates of docs/model.md section 7.
#include <vector>

#include "power_law_fit.hpp"

namespace crater::analysis {

/// pi_R = R (rho_t / m_p)^(1/3), pi_2 = g r_p / v^2, pi_4 = rho_t / rho_p (docs/model.md 7).
struct PiGroups {
  double pi_R = 0.0, pi_2 = 0.0, pi_4 = 0.0;
};
PiGroups piGroups(double rim_radius, double rho_target, double projectile_mass, double g, double r_p, double v,
                  double rho_projectile);

/// mu and b of the pi-scaling law from its exponent a (docs/model.md 7): mu = -2a/(1+a),
/// b = (2 + mu - 6 nu) / (3 (2 + mu)).
struct ScalingExponents {
  double mu = 0.0, b = 0.0;
};
ScalingExponents scalingExponents(double a, double nu = 1.0 / 3.0);

/// pi_R = C0 pi_2^a pi_4^b with a = -mu/(2+mu), b = (2 + mu - 6 nu)/(3(2+mu)), nu = 1/3: a is
/// fitted over a velocity series of one material, then mu = -2a/(1+a), b, and C0 = K / pi_4^b
/// with K the fitted prefactor. Errors are propagated from the fit (with its covariance).
struct PiScalingFit {
  double a = 0.0, se_a = 0.0;
  double mu = 0.0, se_mu = 0.0;
  double b = 0.0, se_b = 0.0;
  double C0 = 0.0, se_log10_C0 = 0.0;
  double nu = 1.0 / 3.0;
  int n = 0;
};
/// `pi_4` is the material's (mean) density ratio.
PiScalingFit fitPiScaling(const std::vector<double>& pi_2, const std::vector<double>& pi_R, double pi_4,
                          double nu = 1.0 / 3.0);

/// C0 at a given exponent a (e.g. the experiments'): the geometric mean over the points of
/// pi_R / (pi_2^a pi_4^b), b = b(a) as in fitPiScaling. This is the crater-planning C0 of the
/// material library (crater plan), from a velocity series whose own fitted a is uncertain.
double C0AtExponent(const std::vector<double>& pi_2, const std::vector<double>& pi_R, double pi_4, double a,
                    double nu = 1.0 / 3.0);

/// R_w / r_p = [ (1/f - 1) P_c0 / (rho_0 g r_p) ]^(1/alpha) (v / c_s0)^(beta/alpha) (docs/model.md 7).
double seismicRegionRadius(double f, double P_c0, double rho0, double g, double r_p, double v, double c_s0,
                           double alpha, double beta);
/// P_c0 / P_0 at l: (rho_0 c_s0^2 / (2 P_0))^(6/5) (v / c_s0)^(6/5) (l / r_p)^(-3) (docs/model.md 7).
double peakPressureEstimate(double rho0, double c_s0, double P0, double v, double l_over_rp);

}  // namespace crater::analysis
