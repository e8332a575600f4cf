// Physics: a graded r-z target (resolution.graded_radius, docs/model.md 1c): the lattice, a
// wave crossing the grading, momentum across it, a quiet unstruck target, the energy budget of a
// quick impact, bit-identical states for 1 and 2 threads and on resume; a projectile finer than the
// sand (resolution.projectile_h); a contact zone (resolution.contact_h).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "scene/graded_lattice.hpp"
#include "scene/graded_lattice_3d.hpp"
#include "scene/setup.hpp"
#include "sph/integrator.hpp"
#include "run_test_support.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {

Scene gradedScene(double h, double radius, double h_far, double ratio) {
  Scene s;
  s.geometry = Geometry::RZ;
  s.h = h;
  s.graded_radius = radius;
  s.h_far = h_far;
  s.grading_ratio = ratio;
  return s;
}

/// The quick rz impact (h = 2.5 mm, 4 cm target) graded beyond 1.5 cm to 7.5 mm.
nlohmann::json gradedImpact(double end_time) {
  auto j = testutil::smallImpactScene(0.04, 0.0025, end_time);
  j["geometry"] = "rz";
  j["resolution"]["graded_radius"] = 0.015;
  j["resolution"]["h_far"] = 0.0075;
  j["resolution"]["grading_ratio"] = 1.1;
  return j;
}

/// The quick rz impact with a contact zone (docs/model.md 1c): h / 2 within 5 mm of the
/// impact point, shells by 1.25 to h, the lattice of h to 2 cm, then shells to 7.5 mm.
nlohmann::json contactZoneImpact(double end_time) {
  auto j = gradedImpact(end_time);
  j["resolution"]["graded_radius"] = 0.02;
  j["resolution"]["grading_ratio"] = 1.25;
  j["resolution"]["contact_h"] = 0.00125;
  j["resolution"]["contact_radius"] = 0.005;
  j["resolution"]["projectile_h"] = "fitted";
  return j;
}

/// The same scene in 3d, the quarter through the planes x = 0 and y = 0.
nlohmann::json gradedImpact3dQuarter(double end_time) {
  auto j = gradedImpact(end_time);
  j["geometry"] = "3d";
  j["symmetry"] = {{"x", true}, {"y", true}};
  return j;
}

/// Scene s run to t on 1 and on 2 threads: the two final states bit for bit; the 2-thread run.
Simulation runOnOneAndTwoThreads(const Scene& s, double t) {
  omp_set_num_threads(1);
  const Simulation one = testutil::runScene(s, t);
  omp_set_num_threads(2);
  Simulation two = testutil::runScene(s, t);
  testutil::expectSameState(one.particles(), two.particles());
  return two;
}

}  // namespace

TEST(GradedTarget, TheLatticeIsUniformInsideAndGrowsByTheRatioOutside) {
  const Scene s = gradedScene(0.002, 0.02, 0.008, 1.1);
  const auto pts = gradedPoints(s, 0.1);
  double area = 0.0;
  std::map<double, int> spacings;  // shell spacing -> rings
  size_t inner = 0;
  for (const GradedPoint& p : pts) {
    area += p.area;
    const double d = std::hypot(p.r, p.z);
    if (d <= s.graded_radius) ++inner;
    if (d <= s.graded_radius - 2.01 * s.h) {  // inside the junction's kernel: the square lattice as it is
      EXPECT_EQ(p.spacing, s.h);
      EXPECT_EQ(p.area, s.h * s.h);
      EXPECT_NEAR(std::fmod(p.r / s.h, 1.0), 0.5, 1e-9);
    }
    EXPECT_GE(p.r, 0.0);
    EXPECT_LT(p.z, 0.0);
  }
  // The points' areas tile the quarter disk out to the extent, where the last shell ends
  // (within one perimeter strip of the lattice's staircase).
  const double edge = 0.1;
  EXPECT_NEAR(area, 0.25 * M_PI * edge * edge, 0.5 * M_PI * s.graded_radius * s.h);
  // Shell spacings: sqrt(area) follows h q^k to within the rounding of the ring count.
  const double uniform_inner = 0.25 * M_PI * s.graded_radius * s.graded_radius / (s.h * s.h);
  EXPECT_NEAR(double(inner), uniform_inner, 0.5 * M_PI * s.graded_radius / s.h);
  double largest = 0.0;
  for (const GradedPoint& p : pts) largest = std::max(largest, p.spacing);
  EXPECT_NEAR(largest, s.h_far, 0.05 * s.h_far);
  std::printf("%zu points (%zu inside the graded radius), area %.4g of %.4g m^2\n", pts.size(), inner, area,
              0.25 * M_PI * edge * edge);
}

// A contact zone (resolution.contact_h): the square lattice of contact_h as it is within the
// contact radius, its shells from contact_h up to h, the lattice of h as it is between their end
// and the graded radius; the areas still tile the quarter disk.
TEST(GradedTarget, AContactZoneIsFineWithinItsRadiusAndTheLatticeOfHBeyondItsShells) {
  Scene s = gradedScene(0.002, 0.04, 0.008, 1.1);
  s.contact_h = 0.0005;
  s.contact_radius = 0.005;
  const double outer = contactZoneOuterRadius(s), rc = 2.01;
  const std::vector<double> shells = contactShellSpacings(s);
  ASSERT_FALSE(shells.empty());
  EXPECT_NEAR(shells.front(), s.contact_h * s.grading_ratio, 1e-15);
  EXPECT_EQ(shells.back(), s.h);
  for (size_t k = 1; k < shells.size(); ++k) EXPECT_GT(shells[k], shells[k - 1]);
  const auto pts = gradedPoints(s, 0.1);
  double area = 0.0, finest = 1.0;
  size_t fine = 0, middle = 0;
  for (const GradedPoint& p : pts) {
    area += p.area;
    finest = std::min(finest, p.spacing);
    const double d = std::hypot(p.r, p.z);
    if (d <= s.contact_radius - rc * s.contact_h) {  // the contact zone's lattice as it is
      ++fine;
      EXPECT_EQ(p.spacing, s.contact_h);
      EXPECT_EQ(p.area, s.contact_h * s.contact_h);
      EXPECT_NEAR(std::fmod(p.r / s.contact_h, 1.0), 0.5, 1e-9);
    }
    if (d > outer + rc * s.h && d < s.graded_radius - rc * s.h) {  // the lattice of h as it is
      ++middle;
      EXPECT_EQ(p.spacing, s.h);
      EXPECT_EQ(p.area, s.h * s.h);
      EXPECT_NEAR(std::fmod(p.r / s.h, 1.0), 0.5, 1e-9);
    }
  }
  EXPECT_GT(fine, 50u);
  EXPECT_GT(middle, 100u);
  // A junction point's spacing is the mean distance to its 4 nearest neighbours (neighbourSpacing),
  // a little below contact_h where the staircase crowds them; nothing is finer than that.
  EXPECT_GE(finest, 0.95 * s.contact_h);
  // Three staircases now (the contact zone's edge, the end of its shells, the graded radius).
  const double edge = 0.1;
  EXPECT_NEAR(area, 0.25 * M_PI * edge * edge,
              0.5 * M_PI * (s.contact_radius * s.contact_h + outer * s.h + s.graded_radius * s.h));
  std::printf("contact zone: %zu shells to %.4g m, %zu points (%zu fine, %zu at h inside), area %.5g of %.5g m^2\n",
              shells.size(), outer, pts.size(), fine, middle, area, 0.25 * M_PI * edge * edge);
}

// The 3d lattice (quarter, half, full): the cubic lattice as it is inside the junction, the
// points' volumes tiling the hemisphere (of the azimuth the planes leave), the shells' spacing
// up to h_far, and the quarter the full lattice's quarter in count.
TEST(GradedTarget, The3dLatticeIsCubicInsideAndItsVolumesTileTheHemisphere) {
  const double extent = 0.06;
  std::map<int, size_t> counts;
  for (int planes = 0; planes <= 2; ++planes) {
    Scene s = gradedScene(0.002, 0.02, 0.005, 1.1);  // h_far reached within the extent
    s.geometry = Geometry::ThreeD;
    s.symmetry_x = planes >= 1;
    s.symmetry_y = planes >= 2;
    const auto pts = gradedPoints3d(s, extent);
    const double share = planes == 0 ? 1.0 : planes == 1 ? 0.5 : 0.25;
    double volume = 0.0, largest = 0.0;
    size_t inner = 0;
    for (const GradedPoint3d& p : pts) {
      volume += p.volume;
      largest = std::max(largest, p.spacing);
      const double d = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      if (d <= s.graded_radius) ++inner;
      if (d <= s.graded_radius - 2.01 * s.h) {  // inside the junction's kernel: the cubic lattice as it is
        EXPECT_EQ(p.spacing, s.h);
        EXPECT_EQ(p.volume, s.h * s.h * s.h);
        EXPECT_NEAR(std::fmod(std::abs(p.x) / s.h, 1.0), 0.5, 1e-9);
      }
      EXPECT_LT(p.z, 0.0);
      if (s.symmetry_x) { EXPECT_GT(p.x, 0.0); }
      if (s.symmetry_y) { EXPECT_GT(p.y, 0.0); }
    }
    const double hemisphere = share * 2.0 / 3.0 * M_PI * std::pow(extent, 3);
    // Within the lattice's staircase at the junction (its surface times h / 2) and the junction's
    // volume normalisation (a few percent of the shells it touches).
    EXPECT_NEAR(volume, hemisphere, 0.02 * hemisphere);
    EXPECT_NEAR(double(inner), share * 2.0 / 3.0 * M_PI * std::pow(s.graded_radius / s.h, 3),
                share * 2.0 * M_PI * std::pow(s.graded_radius / s.h, 2));
    EXPECT_NEAR(largest, s.h_far, 0.1 * s.h_far);
    counts[planes] = pts.size();
    std::printf("3d graded lattice, %d plane(s): %zu points (%zu inside the graded radius), volume %.4g of %.4g m^3\n",
                planes, pts.size(), inner, volume, hemisphere);
  }
  EXPECT_NEAR(double(counts[2]), 0.25 * double(counts[0]), 0.05 * double(counts[2]));
}

// Momentum across the grading: the pair kernel at h_ab = (h_a + h_b) / 2 is one for both
// directions, so pair forces are equal and opposite (global steps, 3d, no gravity, no walls).
TEST(GradedTarget, FreeCollisionAcrossTheGradingKeepsMomentumToRoundOff) {
  const Material sand = testutil::quartz();
  Particles P = testutil::polycarbonateStrikingSand(sand);
  for (size_t i = 0; i < P.size(); ++i) {
    // The sand's h grows by 10% per layer downward (z from 0 to -6 h).
    const double depth_layers = std::max(0.0, -P.x[i].z() / 0.002 - 0.5);
    P.h[i] = 0.002 * std::pow(1.1, depth_layers);
  }
  SolverConfig cfg = testutil::plainConfig(0.002);
  cfg.variable_h = true;
  const double drift = testutil::momentumDrift(P, cfg, {sand, testutil::polycarbonate()}, 300);
  double moved = 0.0;
  for (size_t i = 0; i < P.size(); ++i)
    if (P.body[i] == kTarget && P.x[i].z() < -4 * 0.002) moved = std::max(moved, P.v[i].norm());
  EXPECT_GT(moved, 1.0) << "the collision reached the coarse layers";
  EXPECT_LT(drift, 1e-13);
}

namespace {
/// A ball of pre-compressed quartz (P0 = 1e5 Pa, no gravity, radius 8 cm) in r-z, uniform
/// (h = 2 mm) or graded beyond 3.6 cm to 4 mm, its outer two spacings held, at the density rho
/// (0: the granular law's at P0). Settled with damping.
constexpr double kBallGradedRadius = 0.036;
constexpr double kBallPressure = 1e5;
struct Ball {
  Particles P;
  SolverConfig cfg;
  std::vector<double> dist;  ///< each particle's distance from the centre at the start
};
Ball settledBall(bool graded, double rho = 0.0) {
  const Material sand = testutil::quartz();
  const double h = 0.002, extent = 0.08, P0 = kBallPressure;
  if (rho == 0.0) rho = sand.granular.density(P0);
  const Scene s = gradedScene(h, graded ? kBallGradedRadius : extent, 0.004, 1.1);
  Ball b;
  for (const GradedPoint& g : gradedPoints(s, extent))
    for (double zs : {1.0, -1.0}) {
      const double d = std::hypot(g.r, g.z);
      if (d > extent) continue;
      b.P.add(Vec3(g.r, 0, zs * g.z), Vec3::Zero(), rho, 2 * M_PI * g.r * rho * g.area, 0, d > extent - 2 * g.spacing,
              kTarget, g.spacing);
      b.dist.push_back(d);
    }
  b.cfg = testutil::plainConfig(h);
  b.cfg.geometry = Geometry::RZ;
  b.cfg.variable_h = graded;
  b.cfg.ghosts = {{GhostRule::Mirror, 0, 0.0, 0.0}};
  // The shells' junction with the square lattice is not an SPH equilibrium: damped relaxation.
  SolverConfig damped = b.cfg;
  const double vp = sand.granular.vp(P0);
  damped.damping_rate = M_PI * vp / extent;
  RateEvaluator ev(damped, {sand});
  Integrator integ;
  for (double t = 0.0; t < 30.0 / damped.damping_rate;) t += integ.step(b.P, ev, 1.0);
  for (auto& v : b.P.v) v.setZero();
  return b;
}
/// The radial velocity of every particle at the times `at`, after an outgoing radial P-wave
/// pulse (amplitude 1e-5 V_p, centred 1.2 cm from the centre, width 6 mm), minus the same
/// ball's motion without the pulse (what is left of the settling).
std::vector<std::vector<double>> waveField(const Ball& ball, const std::vector<double>& at) {
  const Material sand = testutil::quartz();
  const double vp = sand.granular.vp(kBallPressure);
  auto run = [&](bool pulse) {
    Particles P = ball.P;
    // An outgoing wave only: with the velocity v n, the compression of a plane P-wave moving
    // outward, strain -v / V_p along n: density rho (1 + v / V_p), deviatoric stress
    // 2 G (-v / V_p) (n n - I / 3).
    const double G = sand.granular.shear_modulus(kBallPressure, sand.granular.density(kBallPressure));
    if (pulse)
      for (size_t i = 0; i < P.size(); ++i) {
        const double d = ball.dist[i];
        if (P.fixed[i] || d <= 0) continue;
        const double v = 1e-5 * vp * std::exp(-std::pow((d - 0.012) / 0.006, 2));
        const Vec3 n = P.x[i] / P.x[i].norm();
        P.v[i] = v * n;
        P.rho[i] *= 1.0 + v / vp;
        P.S[i] += 2.0 * G * (-v / vp) * (n * n.transpose() - Mat3::Identity() / 3.0);
      }
    RateEvaluator ev(ball.cfg, {sand});
    Integrator integ;
    std::vector<std::vector<double>> vr;
    double t = 0.0;
    for (double target : at) {
      while (t < target) t += integ.step(P, ev, std::min(target - t, 0.2 * 0.002 / vp));
      std::vector<double> row(P.size());
      for (size_t i = 0; i < P.size(); ++i) {
        const double d = P.x[i].norm();
        row[i] = d > 0 ? P.v[i].dot(P.x[i]) / d : 0.0;
      }
      vr.push_back(row);
    }
    return vr;
  };
  auto with = run(true);
  const auto without = run(false);
  for (size_t k = 0; k < with.size(); ++k)
    for (size_t i = 0; i < with[k].size(); ++i) with[k][i] -= without[k][i];
  return with;
}
}  // namespace

// The grading is radial about the impact point, so the waves from the impact cross it head-on:
// a spherical P-wave from inside the fine zone. The wave amplitudes are shell means (the radial
// velocity averaged over all rings within 1 mm of a radius): the reflection from a spherical
// grading is as coherent as the wave, the rings' own jitter of the truncated kernel is not.
// Reflected: on each of the fine zone's shells more than two kernels inside the junction (the
// fine lattice is the same one), the largest graded minus uniform once the pulse has reached
// the graded radius, against the incident pulse's peak on the same shell (a spherical wave's
// amplitude goes as 1 / d both ways, so this is the junction's reflection coefficient, wherever
// it is read). The same difference before the pulse reaches the junction shows how far the two
// fine zones' states agree. Transmitted: the shell mean's peak 1.5 cm beyond the grading,
// against the uniform ball's.
TEST(GradedTarget, ASphericalPWaveCrossesTheGradingWithoutReflection) {
  const Material sand = testutil::quartz();
  const double vp = sand.granular.vp(kBallPressure);
  std::vector<double> at;
  for (int k = 1; k <= 200; ++k) at.push_back(k * 0.05 / vp / 200.0);
  const double Rg = kBallGradedRadius, fine = Rg - 0.008;  // two kernels inside the junction
  // The graded ball settles 1.4e-5 less dense inside than it starts (the junction's pressure
  // forces are not quite in balance): at 1e5 Pa that is 4% of the pressure and 0.7% of V_p, and
  // the two pulses parted by 5% of their amplitude before either reached the junction. The
  // uniform ball is therefore built at the graded one's settled density inside `fine`, so that
  // the two differ by the junction alone.
  const Ball gb = settledBall(true);
  double fine_rho = 0.0;
  int n_fine = 0;
  for (size_t i = 0; i < gb.P.size(); ++i)
    if (gb.dist[i] < fine) { fine_rho += gb.P.rho[i]; ++n_fine; }
  fine_rho /= n_fine;
  const Ball ub = settledBall(false, fine_rho);
  const auto u = waveField(ub, at), g = waveField(gb, at);
  // Shell mean of field f at time k around radius d (width: within 1 mm).
  auto shellMean = [&](const Ball& b, const std::vector<std::vector<double>>& f, size_t k, double d) {
    double sum = 0.0;
    int n = 0;
    for (size_t i = 0; i < b.P.size(); ++i)
      if (std::abs(b.dist[i] - d) < 0.001) { sum += f[k][i]; ++n; }
    return n ? sum / n : 0.0;
  };
  // The shells read: from 1.6 cm (the outgoing pulse, centred at 1.2 cm and 6 mm wide, has
  // left them before its reflection comes back) to `fine`.
  double incident_at_rg = 0.0, reflected = 0.0, apart_before = 0.0;
  const double t_cross = (Rg - 0.012) / vp;
  for (size_t k = 0; k < at.size(); ++k) incident_at_rg = std::max(incident_at_rg, std::abs(shellMean(ub, u, k, Rg)));
  for (double d = 0.016; d < fine; d += 0.002) {
    double incident = 0.0, back = 0.0, before = 0.0;
    for (size_t k = 0; k < at.size() && at[k] <= t_cross + 0.02 / vp; ++k) {
      const double apart = std::abs(shellMean(gb, g, k, d) - shellMean(ub, u, k, d));
      if (at[k] < t_cross) {
        incident = std::max(incident, std::abs(shellMean(ub, u, k, d)));
        before = std::max(before, apart);
      } else {
        back = std::max(back, apart);
      }
    }
    reflected = std::max(reflected, back / incident);
    apart_before = std::max(apart_before, before / incident);
  }
  const double probe = Rg + 0.015;
  auto arrival = [&](const Ball& b, const std::vector<std::vector<double>>& f) {
    size_t best = 0;
    for (size_t k = 0; k < at.size(); ++k)
      if (shellMean(b, f, k, probe) > shellMean(b, f, best, probe)) best = k;
    return at[best];  // to 1/200 of the run, 0.3% of the arrival
  };
  const double tu = arrival(ub, u), tg = arrival(gb, g);
  std::printf("V_p %.4g m/s; incident %.4g m/s at the graded radius; reflected %.2f%% of the incident on "
              "the same shell (before the junction %.2f%%); arrival at %.3g m: uniform %.4g s, graded %.4g s "
              "(%+.2f%%); %zu against %zu particles; the graded ball settled %.3g below rho(P0) inside\n",
              vp, incident_at_rg, 100 * reflected, 100 * apart_before, probe, tu, tg, 100 * (tg / tu - 1),
              gb.P.size(), ub.P.size(), 1.0 - fine_rho / sand.granular.density(kBallPressure));
  EXPECT_GT(incident_at_rg, 0.0);
  EXPECT_LT(apart_before, 0.02) << "the two fine zones are in the same state";
  EXPECT_LT(reflected, 0.02);  // issue 36
  EXPECT_NEAR(tg / tu, 1.0, 0.03);
}

// The graded target settles as quietly as the uniform one (test_quiet_target's bounds).
TEST(GradedTarget, AnUnstruckGradedTargetStaysQuiet) { testutil::expectQuiet(gradedImpact(0.05), "graded rz"); }

TEST(GradedTarget, AnUnstruckContactZoneStaysQuiet) {
  testutil::expectQuiet(contactZoneImpact(0.05), "graded rz, contact zone");
}

namespace {
/// The quick graded impact j run to 2 ms on 1 and 2 threads (bit for bit), resumed (bit for bit):
/// the moving particles' h from h to beyond 1.5 h, the energy within 2%.
void expectQuickGradedImpact(nlohmann::json j, const char* label) {
  j["run"]["settle_time"] = 0.0005;
  j["run"]["checkpoint_steps"] = 20;
  const Scene s = parseScene(j);
  const Simulation two = runOnOneAndTwoThreads(s, 0.002);
  double h_min = 1.0, h_max = 0.0;
  const Particles& P = two.particles();
  for (size_t i = 0; i < P.size(); ++i)
    if (!P.fixed[i]) { h_min = std::min(h_min, P.h[i]); h_max = std::max(h_max, P.h[i]); }
  std::printf("%s quick impact: %zu particles, moving ones' h %.3g to %.3g m, energy error %.3g after 2 ms\n", label,
              P.size(), h_min, h_max, two.energyError());
  EXPECT_EQ(h_min, s.impactSpacing());
  EXPECT_GT(h_max, 1.5 * s.h);
  EXPECT_LT(std::abs(two.energyError()), 0.02);
  testutil::expectResumeIsBitIdentical(s, 0.00113, 0.002, two, std::string("craterlab_") + label);
}
}  // namespace

TEST(GradedTarget, AQuickImpactKeepsItsEnergyAndIsThreadIndependentAndResumes) {
  expectQuickGradedImpact(gradedImpact(0.002), "graded_rz");
}

TEST(GradedTarget, AQuickImpactOnAContactZoneKeepsItsEnergyAndIsThreadIndependentAndResumes) {
  // The projectile fitted to the zone's spacing (r_p = 4 contact_h: the zone's own lattice).
  const Scene s = parseScene(contactZoneImpact(0.002));
  EXPECT_EQ(s.projectileSpacing(), s.contact_h);
  // A zone's ejecta dilate no further than half rho_0 by default (docs/model.md 1e), written in
  // its scene.
  EXPECT_EQ(s.density_floor, Scene::kDensityFloor);
  EXPECT_EQ(s.resolved()["numerics"]["density_floor"], Scene::kDensityFloor);
  expectQuickGradedImpact(contactZoneImpact(0.002), "contact_zone_rz");
}

// A wall particle's rates come from its moving neighbours alone (a wall pair has no relative
// velocity), so its step follows those pairs' h_ab, not its own fine h (RateEvaluator::
// wallStepH): beside sand of 4 h, at its own h the wall stepped at a quarter of the sand's
// step, the fine zone's rate. At rest, with the signal speeds alike, h_ab >= h_sand / 2 puts the
// wall's step at half the sand's or more, and at no more than the sand's.
TEST(GradedTarget, TheWallStepsWithTheSandBesideItNotWithTheFineZone) {
  auto j = testutil::gradedRzScene();
  const Scene s = parseScene(j);
  Particles P;
  buildTarget(s, s.targetMaterial(), P);
  RateEvaluator ev(solverConfigFor(s, s.targetMaterial()), {s.targetMaterial()});
  Rates r;
  ev.evaluate(P, r);
  std::vector<double> ratios;
  for (size_t i = 0; i < P.size(); ++i) {
    if (!P.fixed[i]) continue;
    double sand = std::numeric_limits<double>::infinity(), h_sand = 0.0;
    ev.forEachNeighbour(i, [&](size_t k) {
      if (!P.fixed[k] && r.dt[k] < sand) sand = r.dt[k], h_sand = P.h[k];
    });
    ASSERT_TRUE(std::isfinite(sand)) << "wall particle " << i << " has moving neighbours";
    ASSERT_LT(P.h[i], h_sand) << "the wall is finer than the sand beside it";
    ratios.push_back(r.dt[i] / sand);
  }
  std::sort(ratios.begin(), ratios.end());
  std::printf("wall: %zu particles, step / the sand's beside it: %.3f to %.3f, median %.3f\n", ratios.size(),
              ratios.front(), ratios.back(), ratios[ratios.size() / 2]);
  EXPECT_GE(ratios.front(), 0.5);
  EXPECT_LE(ratios.back(), 1.0);
}

TEST(GradedTarget, AGraded3dQuarterStaysQuiet) { testutil::expectQuiet(gradedImpact3dQuarter(0.05), "graded 3d quarter"); }

TEST(GradedTarget, AQuick3dImpactKeepsItsEnergyAndIsThreadIndependentAndResumes) {
  expectQuickGradedImpact(gradedImpact3dQuarter(0.002), "graded_3d_quarter");
}

TEST(GradedTarget, AFinerProjectileTouchesTheSurfaceAndKeepsItsEnergyOnAnyThreadCount) {
  // resolution.projectile_h = h / 2 on the uniform quick rz target: the projectile's rings at
  // their own spacing and h (the variable-h path), its lowest layer h_p / 2 above the surface.
  auto j = testutil::smallImpactScene(0.04, 0.0025, 0.002);
  j["geometry"] = "rz";
  j["run"]["settle_time"] = 0.0005;
  j["resolution"]["projectile_h"] = 0.00125;
  const Scene s = parseScene(j);
  const Simulation two = runOnOneAndTwoThreads(s, 0.002);
  Scene coarse = s;
  coarse.projectile_h = 0.0;
  Particles Pc, Pf;
  buildProjectile(coarse, coarse.projectileMaterial(), Pc);
  buildProjectile(s, s.projectileMaterial(), Pf);
  ASSERT_GT(Pc.size(), 0u);
  EXPECT_EQ(Pf.size(), 4 * Pc.size());  // twice the rings across, twice the layers
  double z_low = 1.0, mass_c = 0.0, mass_f = 0.0;
  for (size_t i = 0; i < Pf.size(); ++i) {
    EXPECT_EQ(Pf.h[i], 0.00125);
    z_low = std::min(z_low, Pf.x[i].z());
    mass_f += Pf.mass[i];
  }
  for (size_t i = 0; i < Pc.size(); ++i) mass_c += Pc.mass[i];
  EXPECT_DOUBLE_EQ(z_low, 0.5 * 0.00125);
  EXPECT_NEAR(mass_f, mass_c, 1e-12 * mass_c);  // the body's nominal mass either way
  std::printf("finer projectile: %zu rings against %zu, energy error %.3g after 2 ms\n", Pf.size(), Pc.size(),
              two.energyError());
  EXPECT_LT(std::abs(two.energyError()), 0.02);
}

TEST(GradedTarget, AFittedProjectileHasItsNominalFaceAtEveryH) {
  // resolution.projectile_h = "fitted": r_p / ceil(r_p / h), so that whole rings and layers fill
  // r_p = 0.5 cm and the 1 cm height. At h = 0.3 cm the sand's lattice would put the face at
  // 0.6 cm (rings at 0.15 and 0.45 cm); fitted, the spacing is 0.25 cm and the face at 0.5 cm.
  // Where r_p is a multiple of h the fitted lattice is the sand's, and the scene keeps its text.
  auto j = testutil::smallImpactScene(0.04, 0.003, 0.002);
  j["geometry"] = "rz";
  j["resolution"]["projectile_h"] = "fitted";
  const Scene s = parseScene(j);
  EXPECT_NEAR(s.projectile_h, 0.0025, 1e-15);
  Particles P;
  buildProjectile(s, s.projectileMaterial(), P);
  double r_out = 0.0, z_lo = 1.0, z_hi = -1.0;
  for (size_t i = 0; i < P.size(); ++i) {
    r_out = std::max(r_out, P.x[i].x());
    z_lo = std::min(z_lo, P.x[i].z());
    z_hi = std::max(z_hi, P.x[i].z());
  }
  EXPECT_EQ(P.size(), 2u * 4u);  // 2 rings, 4 layers
  EXPECT_NEAR(r_out + 0.5 * s.projectile_h, 0.005, 1e-15);
  EXPECT_NEAR(z_hi - z_lo + s.projectile_h, 0.01, 1e-15);
  Scene sand = s;
  sand.projectile_h = 0.0;
  Particles Q;
  buildProjectile(sand, sand.projectileMaterial(), Q);
  double q_out = 0.0;
  for (size_t i = 0; i < Q.size(); ++i) q_out = std::max(q_out, Q.x[i].x());
  EXPECT_NEAR(q_out + 0.5 * s.h, 0.006, 1e-15);

  auto k = testutil::smallImpactScene(0.04, 0.0025, 0.002);
  k["geometry"] = "rz";
  const Scene plain = parseScene(k);
  k["resolution"]["projectile_h"] = "fitted";
  const Scene fitted = parseScene(k);
  EXPECT_EQ(fitted.projectileSpacing(), fitted.h);
  EXPECT_EQ(fitted.resolved().dump(), plain.resolved().dump());
}
