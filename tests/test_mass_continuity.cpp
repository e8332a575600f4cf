// Numerics: the mass-weighted continuity (`numerics.continuity = "mass"`, docs/model.md 1e).
// Its density rate is the time derivative of the summation density sum_j m_j W_ij, so it
// follows the particles' configuration: a neighbour whose own density has fallen does not
// count for more volume (the paper's form, rho_i sum_j (m_j/rho_j) ..., lets loose sand
// drive its densities through zero: docs/validation.md). Where all densities are equal the two
// forms are one. The scene field is canonical only where chosen.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene.hpp"
#include "sph/kernel.hpp"
#include "sph/rates.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
constexpr double kH = 0.002;

/// Loose quartz (0.9 rho_0: no pressure, no strength) on a jittered 6^3 lattice, each
/// particle's density then scaled by up to 1 +- `spread` (masses those of the 0.9 rho_0 cells),
/// in a smooth velocity field.
Particles looseBlock(double spread) {
  const Material sand = testutil::quartz();
  Particles P;
  testutil::addBlock(P, 6, 6, 6, kH, Vec3::Zero(), 0.9 * sand.granular.rho0(), Vec3::Zero(), 0, kTarget);
  uint64_t seed = 12345;
  auto uniform = [&seed] {  // in [-1, 1)
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) / double(1ull << 52) - 1.0;
  };
  for (size_t i = 0; i < P.size(); ++i) {
    P.x[i] += 0.1 * kH * Vec3(uniform(), uniform(), uniform());
    P.rho[i] *= 1.0 + spread * uniform();
    const Vec3& x = P.x[i];
    P.v[i] = Vec3(30.0 * x.x() + 50.0 * x.y() * x.z() / kH, -20.0 * x.z(), 40.0 * x.x() - 10.0 * x.y());
  }
  return P;
}

std::vector<double> densityRates(const Particles& P, bool mass) {
  SolverConfig cfg = testutil::plainConfig(kH);
  cfg.mass_continuity = mass;
  return testutil::quartzDensityRates(P, cfg);
}

/// sum_j m_j W_ij with the particles moved by dt along their velocities.
double summationDensity(const Particles& P, size_t i, double dt) {
  const GaussianKernel W(kH, 2.0, 3);
  double rho = 0.0;
  for (size_t j = 0; j < P.size(); ++j) {
    if (j == i) continue;
    const Vec3 d = (P.x[i] + dt * P.v[i]) - (P.x[j] + dt * P.v[j]);
    rho += P.mass[j] * W.value(d.squaredNorm());
  }
  return rho;
}
}  // namespace

TEST(MassContinuity, ItsRateIsTheRateOfTheSummationDensity) {
  const Particles P = looseBlock(0.3);
  const std::vector<double> rate = densityRates(P, true);
  const double dt = 1e-7;
  double worst = 0.0, scale = 0.0;
  for (size_t i = 0; i < P.size(); ++i) {
    const double fd = (summationDensity(P, i, dt) - summationDensity(P, i, -dt)) / (2 * dt);
    worst = std::max(worst, std::abs(rate[i] - fd));
    scale = std::max(scale, std::abs(fd));
  }
  std::printf("largest |drho/dt - d/dt sum m W| %.3g of %.3g kg/m^3/s\n", worst, scale);
  EXPECT_GT(scale, 1e3);
  EXPECT_LT(worst, 1e-6 * scale);
}

TEST(MassContinuity, ANeighboursLowDensityDoesNotInflateTheRate) {
  // Halving every other particle's density leaves the mass form's rates as they were; the
  // paper's form counts those particles' volumes double.
  Particles P = looseBlock(0.0);
  const std::vector<double> mass0 = densityRates(P, true), paper0 = densityRates(P, false);
  double same = 0.0, scale = 0.0;
  for (size_t i = 0; i < P.size(); ++i) {
    same = std::max(same, std::abs(mass0[i] - paper0[i]));
    scale = std::max(scale, std::abs(paper0[i]));
  }
  EXPECT_LT(same, 1e-12 * scale) << "equal densities: the two forms are one";
  for (size_t i = 0; i < P.size(); i += 2) P.rho[i] *= 0.5;
  const std::vector<double> mass1 = densityRates(P, true), paper1 = densityRates(P, false);
  double mass_change = 0.0, paper_change = 0.0;
  for (size_t i = 1; i < P.size(); i += 2) {  // the particles whose own density was kept
    mass_change = std::max(mass_change, std::abs(mass1[i] - mass0[i]));
    paper_change = std::max(paper_change, std::abs(paper1[i] - paper0[i]));
  }
  EXPECT_LT(mass_change, 1e-12 * scale);
  EXPECT_GT(paper_change, 0.1 * scale);
}

TEST(MassContinuity, TheSceneFieldIsCanonicalOnlyWhereChosen) {
  EXPECT_TRUE(testutil::expectNumericsChoice("continuity", "mass", "summation").mass_continuity);
}
