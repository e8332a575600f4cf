// Unit: weighted least-squares power-law fits recover exact exponents and give correct standard
// errors; the pi-scaling fit of docs/model.md 7 recovers a, mu, b = mu / (3 (2 + mu)) and C0.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pi_scaling.hpp"
#include "power_law_fit.hpp"

using namespace crater::analysis;

TEST(Fits, PowerLawRecoversExactData) {
  std::vector<double> x, y;
  for (double v = 1.0; v < 30.0; v *= 1.7) {
    x.push_back(v);
    y.push_back(3.7 * std::pow(v, -2.35));
  }
  const auto f = fitPowerLaw(x, y);
  EXPECT_NEAR(f.exponent, -2.35, 1e-9);
  EXPECT_NEAR(f.coefficient(), 3.7, 1e-9);
  EXPECT_LT(f.se_exponent, 1e-9);
  // Weights do not move an exact fit.
  std::vector<double> w(x.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = 1.0 + double(i);
  EXPECT_NEAR(fitPowerLaw(x, y, w).exponent, -2.35, 1e-9);
}

TEST(Fits, StandardErrorsMatchTheScatterOfRepeatedNoisyFits) {
  // Many synthetic data sets with known log-normal noise: the spread of the fitted slopes must
  // match the standard error each fit reports (within sampling error of the spread, ~5%).
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> noise(0.0, 0.05);
  const int sets = 4000;
  double sum = 0.0, sum2 = 0.0, se_mean = 0.0;
  std::vector<double> x;
  for (int i = 0; i < 12; ++i) x.push_back(std::pow(10.0, 0.1 * i));
  for (int s = 0; s < sets; ++s) {
    std::vector<double> y;
    for (double v : x) y.push_back(2.0 * std::pow(v, 1.5) * std::pow(10.0, noise(rng)));
    const auto f = fitPowerLaw(x, y);
    sum += f.exponent;
    sum2 += f.exponent * f.exponent;
    se_mean += f.se_exponent;
  }
  const double mean = sum / sets, sd = std::sqrt(sum2 / sets - mean * mean);
  se_mean /= sets;
  EXPECT_NEAR(mean, 1.5, 3.0 * sd / std::sqrt(double(sets)));
  EXPECT_NEAR(se_mean / sd, 1.0, 0.05);
  // Analytic: sd(slope) = sigma / sqrt(sum (lx - mean lx)^2).
  double m = 0.0, sxx = 0.0;
  for (double v : x) m += std::log10(v) / double(x.size());
  for (double v : x) sxx += std::pow(std::log10(v) - m, 2);
  EXPECT_NEAR(sd, 0.05 / std::sqrt(sxx), 0.05 * 0.05 / std::sqrt(sxx));
}

TEST(Fits, PiScalingRecoversTheExponents) {
  // Synthetic crater radii from pi_R = C0 pi_2^a pi_4^b with mu = 0.4, nu = 1/3.
  const double mu = 0.4, a = -mu / (2 + mu), b = mu / (3 * (2 + mu)), C0 = 1.1, pi4 = 1.3;
  std::vector<double> p2, pR;
  for (double v : {100.0, 200.0, 300.0, 1000.0}) {
    const double pi2 = 9.8 * 0.005 / (v * v);
    p2.push_back(pi2);
    pR.push_back(C0 * std::pow(pi2, a) * std::pow(pi4, b));
  }
  const auto f = fitPiScaling(p2, pR, pi4);
  EXPECT_NEAR(f.a, a, 1e-9);
  EXPECT_NEAR(f.mu, mu, 1e-9);
  EXPECT_NEAR(f.b, f.mu / (3 * (2 + f.mu)), 1e-12);
  EXPECT_NEAR(f.b, b, 1e-9);
  EXPECT_NEAR(f.C0, C0, 1e-9);
  // The planning C0 at the true exponent is C0; at another exponent it is the geometric mean of
  // the ratios, so a scatter of x1.2 and /1.2 about the law cancels.
  EXPECT_NEAR(C0AtExponent(p2, pR, pi4, a), C0, 1e-12);
  std::vector<double> scattered = pR;
  scattered[0] *= 1.2;
  scattered[1] /= 1.2;
  EXPECT_NEAR(C0AtExponent(p2, scattered, pi4, a), C0, 1e-12);
  const double a2 = -0.18, b2 = (-2 * a2 / (1 + a2)) / (3 * (2 + -2 * a2 / (1 + a2)));
  EXPECT_NEAR(C0AtExponent({p2[0]}, {pR[0]}, pi4, a2), pR[0] / (std::pow(p2[0], a2) * std::pow(pi4, b2)), 1e-12);
  // Groups from dimensional quantities.
  const auto g = piGroups(0.05, 1500.0, 0.001, 9.8, 0.005, 100.0, 1200.0);
  EXPECT_NEAR(g.pi_R, 0.05 * std::cbrt(1.5e6), 1e-12);
  EXPECT_NEAR(g.pi_2, 9.8 * 0.005 / 1e4, 1e-18);
  EXPECT_NEAR(g.pi_4, 1.25, 1e-15);
}

TEST(Fits, AnalyticEstimatesFollowMODEL7) {
  // With alpha = 3, beta = 6/5 the seismic radius grows as v^(2/5).
  const double r1 = seismicRegionRadius(0.6, 1e5, 1500, 9.8, 0.005, 100, 200, 3.0, 1.2);
  const double r2 = seismicRegionRadius(0.6, 1e5, 1500, 9.8, 0.005, 1000, 200, 3.0, 1.2);
  EXPECT_NEAR(r2 / r1, std::pow(10.0, 0.4), 1e-12);
  EXPECT_NEAR(peakPressureEstimate(1500, 200, 73.5, 100, 2.0) / peakPressureEstimate(1500, 200, 73.5, 100, 4.0), 8.0, 1e-12);
}
