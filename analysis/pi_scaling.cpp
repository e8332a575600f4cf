#include "pi_scaling.hpp"

#include <cmath>

namespace crater::analysis {

PiGroups piGroups(double R, double rho_t, double m_p, double g, double r_p, double v, double rho_p) {
  return PiGroups{R * std::cbrt(rho_t / m_p), g * r_p / (v * v), rho_t / rho_p};
}

ScalingExponents scalingExponents(double a, double nu) {
  ScalingExponents e;
  e.mu = -2.0 * a / (1.0 + a);
  e.b = (2.0 + e.mu - 6.0 * nu) / (3.0 * (2.0 + e.mu));
  return e;
}

PiScalingFit fitPiScaling(const std::vector<double>& pi_2, const std::vector<double>& pi_R, double pi_4, double nu) {
  const PowerLawFit p = fitPowerLaw(pi_2, pi_R);
  PiScalingFit f;
  f.nu = nu;
  f.n = p.n;
  f.a = p.exponent;
  f.se_a = p.se_exponent;
  const ScalingExponents e = scalingExponents(f.a, nu);
  f.mu = e.mu;
  const double dmu_da = -2.0 / ((1.0 + f.a) * (1.0 + f.a));
  f.se_mu = std::abs(dmu_da) * f.se_a;
  f.b = e.b;
  const double db_dmu = (6.0 * nu) / (3.0 * (2.0 + f.mu) * (2.0 + f.mu));
  const double db_da = db_dmu * dmu_da;
  f.se_b = std::abs(db_da) * f.se_a;
  // log10 C0 = log10 K - b(a) log10 pi_4, with var from (log10 K, a) and their covariance.
  const double L = std::log10(pi_4);
  f.C0 = std::pow(10.0, p.log10_coefficient - f.b * L);
  const double g = -db_da * L;  // d log10 C0 / d a
  f.se_log10_C0 = std::sqrt(std::max(0.0, p.se_log10_coefficient * p.se_log10_coefficient +
                                              g * g * f.se_a * f.se_a + 2.0 * g * p.cov));
  return f;
}

double C0AtExponent(const std::vector<double>& pi_2, const std::vector<double>& pi_R, double pi_4, double a,
                    double nu) {
  const double b = scalingExponents(a, nu).b;
  double log_sum = 0.0;
  for (size_t i = 0; i < pi_2.size(); ++i) log_sum += std::log(pi_R[i] / (std::pow(pi_2[i], a) * std::pow(pi_4, b)));
  return pi_2.empty() ? 0.0 : std::exp(log_sum / double(pi_2.size()));
}

double seismicRegionRadius(double f, double P_c0, double rho0, double g, double r_p, double v, double c_s0,
                           double alpha, double beta) {
  return r_p * std::pow((1.0 / f - 1.0) * P_c0 / (rho0 * g * r_p), 1.0 / alpha) * std::pow(v / c_s0, beta / alpha);
}

double peakPressureEstimate(double rho0, double c_s0, double P0, double v, double l_over_rp) {
  return std::pow(rho0 * c_s0 * c_s0 / (2.0 * P0), 1.2) * std::pow(v / c_s0, 1.2) * std::pow(l_over_rp, -3.0);
}

}  // namespace crater::analysis
