// Physics: a frictionless floor ("walls": "slip_floor", docs/model.md 5) made of the mirror
// images of the particles near it, against the fixed particles of "walls": "floor". Sand
// sliding on the slip floor keeps its speed; on the fixed floor it is braked with the sand's
// own friction at every h (the fixed floor is a rough base); no grain passes the plane; a
// released column never stops on the slip floor and does on the fixed one (a heap stops by its
// basal friction). The scene side: no fixed particles, the plane half a spacing below the
// lowest layer, refused where a base is not flat.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "run/simulation.hpp"
#include "scene/lattice.hpp"
#include "scene/setup.hpp"
#include "sph/integrator.hpp"
#include "test_support.hpp"
#include "util/config_reader.hpp"

using namespace crater;

namespace {
nlohmann::json slipColumn() {
  return nlohmann::json::parse(R"({
    "geometry": "rz",
    "target": { "shape": "cylinder", "radius": 0.03, "depth": 0.035, "walls": "slip_floor",
                "shell": 0.005, "material": "quartz" },
    "projectile": null,
    "resolution": { "h": 0.005 },
    "run": { "end_time": 0.6 } })");
}
}  // namespace

TEST(SlipFloor, TheSceneHasNoFixedParticlesAndItsPlaneHalfASpacingBelowTheSand) {
  const Scene s = parseScene(slipColumn());
  EXPECT_EQ(s.resolved()["target"]["walls"], "slip_floor");
  Particles P;
  buildTarget(s, s.targetMaterial(), P);
  double zmin = 1e30;
  for (size_t i = 0; i < P.size(); ++i) {
    EXPECT_FALSE(P.fixed[i]);
    zmin = std::min(zmin, P.x[i].z());
  }
  // The column stands where the fixed floor's would: depth - shell = 3 cm of sand, 6 layers.
  EXPECT_NEAR(zmin, -0.0275, 1e-12);
  const SolverConfig c = solverConfigFor(s, s.targetMaterial());
  ASSERT_EQ(c.ghosts.size(), 2u);  // the axis, then the floor
  EXPECT_EQ(c.ghosts[1].axis, 2);
  EXPECT_NEAR(c.ghosts[1].lo, -0.03, 1e-12);
  EXPECT_FALSE(outsideContainer(s.target, Vec3(0.2, 0.0, -0.029)));
}

TEST(SlipFloor, RefusedWhereTheBaseIsNotFlatAndWithAFloorRadius) {
  auto expectRefused = [](nlohmann::json j, const char* field) {
    try {
      parseScene(j);
      ADD_FAILURE() << field << ": accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto j = slipColumn();
  j["target"]["shape"] = "hemisphere";
  expectRefused(j, "target.walls");
  j = slipColumn();
  j["target"]["floor_radius"] = 0.1;
  expectRefused(j, "target.floor_radius");
}

// A cohesionless heap stops by its basal friction: on the slip floor the released column keeps
// spreading (at 0.6 s its kinetic energy is near its peak), on the fixed floor it comes to rest.
TEST(SlipFloor, AColumnOnItNeverComesToRestButOnTheFixedFloorItDoes) {
  auto collapse = [](nlohmann::json j, const char* name) {
    const std::string out = (std::filesystem::temp_directory_path() / name).string();
    std::filesystem::remove_all(out);
    Simulation sim(parseScene(j));
    RunOptions o;
    o.out_dir = out;
    o.progress = false;
    const RunResult r = sim.run(o);
    std::filesystem::remove_all(out);
    EXPECT_TRUE(r.has_collapse) << name;
    EXPECT_LT(r.collapse.energy_error, 0.02) << name;
    EXPECT_EQ(r.run.escaped_particles, 0) << name;
    std::printf("%s: kinetic energy at the end / peak %.3f, at rest %d\n", name, r.collapse.kinetic_end_over_peak,
                int(r.collapse.at_rest));
    return r.collapse;
  };
  auto fixed = slipColumn();
  fixed["target"]["walls"] = "floor";
  fixed["target"]["floor_radius"] = 0.12;
  const ColumnCollapseResult slip = collapse(slipColumn(), "craterlab_test_slip_column");
  const ColumnCollapseResult rough = collapse(fixed, "craterlab_test_fixed_column");
  EXPECT_FALSE(slip.at_rest);
  EXPECT_GT(slip.kinetic_end_over_peak, 0.5);  // measured 0.97
  EXPECT_TRUE(rough.at_rest);
}

namespace {
/// A periodic (x, y) sand layer D deep, settled from its lithostatic start under gravity, then
/// sliding at v0 in x, on a slip floor at z = 0 or on two fixed layers below z = 0 (the fixed
/// floor). Returns the moving particles' mean x velocity every 1 ms for 30 ms; `lowest` gets
/// their lowest z at the end.
std::vector<double> slidingLayer(double h, double D, double v0, bool slip, double* lowest = nullptr) {
  const Material sand = testutil::quartz();
  const auto& g = sand.granular;
  const double grav = 9.8, rho0 = g.rho0();
  const int n = 8, layers = int(std::lround(D / h));
  Particles P;
  for (int k = slip ? 0 : -2; k < layers; ++k) {
    const double z = (k + 0.5) * h, rho = g.density(rho0 * grav * (D - z));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        P.add(Vec3((i + 0.5) * h, (j + 0.5) * h, z), Vec3::Zero(), rho, rho * h * h * h, 0, k < 0, kTarget, h);
  }
  SolverConfig cfg = testutil::plainConfig(h, grav);
  cfg.ghosts = {{GhostRule::Periodic, 0, 0.0, n * h}, {GhostRule::Periodic, 1, 0.0, n * h}};
  if (slip) cfg.ghosts.push_back({GhostRule::Mirror, 2, 0.0, 0.0});
  cfg.c_floor = g.bulk_sound_speed(rho0 * grav * h, g.density(rho0 * grav * h));
  {
    SolverConfig damped = cfg;
    const double pm = rho0 * grav * 0.5 * D;
    damped.damping_rate = M_PI * g.bulk_sound_speed(pm, g.density(pm)) / D;
    RateEvaluator ev(damped, {sand});
    Integrator integ;
    for (double t = 0.0; t < 30.0 / damped.damping_rate;) t += integ.step(P, ev, 1.0);
  }
  for (size_t i = 0; i < P.size(); ++i)
    if (!P.fixed[i]) P.v[i] = Vec3(v0, 0, 0);
  RateEvaluator ev(cfg, {sand});
  Integrator integ;
  std::vector<double> vx;
  double t = 0.0;
  for (int ms = 0; ms <= 30; ++ms) {
    while (t < ms * 1e-3) t += integ.step(P, ev, ms * 1e-3 - t);
    double s = 0.0, m = 0.0;
    for (size_t i = 0; i < P.size(); ++i)
      if (!P.fixed[i]) { s += P.mass[i] * P.v[i].x(); m += P.mass[i]; }
    vx.push_back(s / m);
  }
  if (lowest) {
    *lowest = 1e30;
    for (size_t i = 0; i < P.size(); ++i)
      if (!P.fixed[i]) *lowest = std::min(*lowest, P.x[i].z());
  }
  return vx;
}
}  // namespace

// On the slip floor the layer's images slide with it: no pair of the layer and its floor has a
// relative tangential velocity, so nothing brakes it (round-off only), and it stays above the
// plane (its lowest layer started h / 2 above it).
TEST(SlipFloor, SandSlidesOnItWithoutFriction) {
  const double h = 0.00516;
  double lowest = 0.0;
  const auto v = slidingLayer(h, 0.03, 0.5, true, &lowest);
  std::printf("slip floor: mean velocity 0.5 -> %.15f m/s in 30 ms, lowest particle %.3f h above it\n", v.back(),
              lowest / h);
  EXPECT_NEAR(v.back(), 0.5, 1e-12);
  EXPECT_GT(lowest, 0.25 * h);
}

// The fixed floor is a rough base: its friction is the sand's, whatever h. A 3 cm layer sliding
// at 0.5 m/s on it decelerates at mu g with mu the Drucker-Prager f of quartz (0.63) plus the
// viscosity's share: measured 0.69 / 0.67 / 0.68 over 30 ms at h = 0.516 / 0.258 / 0.129 cm
// (docs/convergence.md, column collapse). So the columns' runouts do not move with h through it.
TEST(SlipFloor, TheFixedFloorBrakesWithTheSandsFrictionAtEveryH) {
  const double f = testutil::quartz().dp.f;
  double mu[2];
  int k = 0;
  for (double h : {0.00516, 0.00258}) {
    const auto v = slidingLayer(h, 0.03, 0.5, false);
    mu[k] = (v.front() - v.back()) / 0.030 / 9.8;
    std::printf("h %.5f m: mean velocity 0.5 -> %.4f m/s in 30 ms, basal friction %.3f (f = %.2f)\n", h, v.back(),
                mu[k], f);
    EXPECT_NEAR(mu[k], f, 0.15 * f);
    ++k;
  }
  EXPECT_NEAR(mu[1], mu[0], 0.05 * mu[0]);
}
