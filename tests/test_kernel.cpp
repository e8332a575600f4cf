// Unit: Gaussian kernel normalisation and gradient (docs/model.md section 1), alone and in the SPH sums.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sph/gaussian_exp.hpp"
#include "sph/kernel.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
/// Mass of the Gaussian inside radius q h, in D dimensions, analytically.
double truncatedMass(double q, int dim) {
  if (dim == 3) return std::erf(q) - 2.0 / std::sqrt(M_PI) * q * std::exp(-q * q);
  return 1.0 - std::exp(-q * q);
}
}  // namespace

TEST(Kernel, NormalisationMatchesTheTruncatedGaussian) {
  for (int dim : {2, 3}) {
    const double h = 0.01;
    GaussianKernel k(h, 5.0, dim);
    // Radial quadrature of W over the support (Simpson).
    const int n = 20000;
    const double R = 5.0 * h, dr = R / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double r = i * dr;
      const double shell = dim == 3 ? 4 * M_PI * r * r : 2 * M_PI * r;
      const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      sum += w * shell * k.value(r * r * (1 - 1e-12));
    }
    sum *= dr / 3.0;
    EXPECT_NEAR(sum, truncatedMass(5.0 * (1 + GaussianKernel::kTieTolerance), dim), 1e-9) << dim;
    EXPECT_NEAR(truncatedMass(2.0, 3), 0.9540, 1e-4);  // what the default 2h cut-off keeps (3d)
  }
}

TEST(Kernel, GradientIsMinusTwoROverHSquaredTimesW) {
  GaussianKernel k(0.01, 2.0, 3);
  const double r = 0.013, d = 1e-8;
  const double numeric = (k.value((r + d) * (r + d)) - k.value((r - d) * (r - d))) / (2 * d);
  EXPECT_NEAR(k.gradFactor(k.value(r * r)) * r / numeric, 1.0, 1e-6);
  EXPECT_EQ(k.value(4.1 * 0.01 * 0.01 * 4.1), 0.0);  // truncated beyond 2h
}

TEST(Kernel, LatticeSumsAndLinearVelocityField) {
  // Interior particle of a lattice: sum V W is the truncated mass, and with the corrected
  // gradient a linear velocity field gives dS/dt = 2 G dev(eps) exactly, everywhere.
  const double h = 0.002;
  Particles P;
  testutil::addBlock(P, 9, 9, 9, h, Vec3::Zero(), 1200.0, Vec3::Zero(), 0, kProjectile);
  Eigen::Matrix3d E;
  E << 1.0, 0.3, -0.2, 0.1, -0.5, 0.4, 0.25, -0.1, 0.7;
  for (size_t i = 0; i < P.size(); ++i) P.v[i] = E * P.x[i];
  const Material pc = testutil::polycarbonate();
  RateEvaluator ev(testutil::plainConfig(h), {pc});
  Rates r;
  ev.evaluate(P, r);
  const Eigen::Matrix3d eps = 0.5 * (E + E.transpose());
  const Eigen::Matrix3d expect = 2 * pc.elastic.G * (eps - eps.trace() / 3 * Eigen::Matrix3d::Identity());
  for (size_t i = 0; i < P.size(); ++i) EXPECT_NEAR((r.dS[i] - expect).norm() / expect.norm(), 0.0, 1e-9) << i;
  // The centre particle: plain-gradient divergence = kappa tr(E), kappa the lattice moment.
  const size_t c = 4 + 9 * (4 + 9 * 4);
  const GaussianKernel k(h, 2.0, 3);
  double kappa = 0.0;  // -(1/3) sum V (x_j - x_i) . grad W over the lattice
  double mass = k.value(0.0) * h * h * h;
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      for (int d = -2; d <= 2; ++d) {
        const double r2 = h * h * (a * a + b * b + d * d);
        if (r2 == 0.0 || r2 >= k.radius2()) continue;
        kappa += -k.gradFactor(k.value(r2)) * r2 * h * h * h / 3.0;
        mass += k.value(r2) * h * h * h;
      }
  EXPECT_NEAR(-r.drho[c] / (P.rho[c] * E.trace()), kappa, 1e-9);
  // The gradient moment of the Gaussian truncated at 2h is well below 1: (8/(3 sqrt(pi)))
  // int_0^2 s^4 exp(-s^2) ds = 0.8438 in the continuum; the lattice sum is within 1% of it.
  // (Plain-gradient SPH with this kernel therefore underestimates divergences by ~15%.)
  const double s4 = 3 * std::sqrt(M_PI) / 8 * std::erf(2.0) - std::exp(-4.0) * (4.0 + 1.5);
  const double kappa_continuum = 8 / (3 * std::sqrt(M_PI)) * s4;
  EXPECT_NEAR(kappa_continuum, 0.8438, 1e-4);
  EXPECT_NEAR(kappa / kappa_continuum, 1.0, 0.01);
  EXPECT_NEAR(mass / truncatedMass(2.0, 3), 1.0, 0.02);
}

TEST(Kernel, GaussianExpIsExactToRoundOffOverTheWholeRange) {
  // gaussianExp (sph/gaussian_exp.hpp) replaces libm's exp in the kernel and the pair loop: its
  // largest relative error against the exact exp (long double), over every argument a cut-off
  // up to 5 h gives, and the lane version equal to the scalar one bit for bit.
  const int n = 200000;
  double worst = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double x = kGaussianExpMinArg * i / n;
    const long double exact = std::exp(static_cast<long double>(x));
    worst = std::max(worst, double(std::fabs(gaussianExp(x) / exact - 1.0L)));
    const Lanes v = {x, 0.5 * x, 0.25 * x, 0.0};
    const Lanes e = gaussianExp(v);
    for (int l = 0; l < kLanes; ++l) ASSERT_EQ(e[l], gaussianExp(v[l])) << x << " lane " << l;
  }
  EXPECT_LT(worst, kGaussianExpMaxRelError);
  EXPECT_EQ(gaussianExp(0.0), 1.0);
}
