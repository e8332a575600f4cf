#pragma once
// Shared helpers for the tests: scenes from JSON text, small lattices.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "materials/material_library.hpp"
#include "scene/scene.hpp"
#include "util/config_reader.hpp"

namespace crater::testutil {

/// The 3d quartz scene of the issue (100 m/s polycarbonate cylinder), scaled down.
inline nlohmann::json smallImpactScene(double radius = 0.06, double h = 0.005, double end_time = 0.005) {
  return nlohmann::json::parse(R"({
    "geometry": "3d",
    "target": { "shape": "hemisphere", "radius": 0.06, "shell": 0.005,
                "material": "quartz", "porosity": 0.4, "poisson": 0.25 },
    "projectile": { "shape": "cylinder", "radius": 0.005, "height": 0.01,
                    "material": "polycarbonate", "speed": 100.0, "angle_deg": 90 },
    "resolution": { "h": 0.005, "support": 2.0 },
    "gravity": 9.8,
    "run": { "end_time": 0.005, "allow_small_target": true } })")
      .patch(nlohmann::json::array({{{"op", "replace"}, {"path", "/target/radius"}, {"value", radius}},
                                    {{"op", "replace"}, {"path", "/resolution/h"}, {"value", h}},
                                    {{"op", "replace"}, {"path", "/run/end_time"}, {"value", end_time}}}));
}

/// An 8 cm rz target at h = 2.5 mm graded beyond 1.5 cm by 1.3 per shell to 1 cm (4 h): a
/// wall two layers of about h beside sand of 4 h.
inline nlohmann::json gradedRzScene() {
  auto j = smallImpactScene(0.08, 0.0025, 0.001);
  j["geometry"] = "rz";
  j["resolution"]["graded_radius"] = 0.015;
  j["resolution"]["h_far"] = 0.01;
  j["resolution"]["grading_ratio"] = 1.3;
  return j;
}

}  // namespace crater::testutil

#include "sph/particles.hpp"
#include "sph/integrator.hpp"
#include "sph/rates.hpp"

namespace crater::testutil {

/// A cubic lattice block of nx * ny * nz particles of spacing h, lower corner at `origin`.
inline void addBlock(Particles& P, int nx, int ny, int nz, double h, const Vec3& origin, double rho,
                     const Vec3& vel, uint8_t material, Body body = kTarget) {
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        P.add(origin + h * Vec3(i + 0.5, j + 0.5, k + 0.5), vel, rho, rho * h * h * h, material, false, body);
}

inline Material polycarbonate() { return MaterialLibrary::builtin().resolve("polycarbonate", "test"); }
inline Material quartz(double phi = 0.4, double nu = 0.25) {
  return MaterialLibrary::builtin().resolve("quartz", phi, nu, "test");
}

/// A polycarbonate block (4^3 particles) striking a quartz block (10 x 10 x 6) pre-compressed
/// to 1e5 Pa, obliquely at 150 m/s, h = 2 mm, no gravity, no walls.
inline Particles polycarbonateStrikingSand(const Material& sand) {
  Particles P;
  const double h = 0.002;
  addBlock(P, 10, 10, 6, h, Vec3(0, 0, -6 * h), sand.granular.density(1e5), Vec3::Zero(), 0, kTarget);
  addBlock(P, 4, 4, 4, h, Vec3(3 * h, 3 * h, 0.0), 1200.0, Vec3(10.0, 5.0, -150.0), 1, kProjectile);
  return P;
}

/// Total momentum, and the sum of |m v| (the scale of its round-off).
inline Vec3 momentum(const Particles& P, double* scale = nullptr) {
  Vec3 m = Vec3::Zero();
  double s = 0.0;
  for (size_t i = 0; i < P.size(); ++i) {
    m += P.mass[i] * P.v[i];
    s += P.mass[i] * P.v[i].norm();
  }
  if (scale) *scale = s;
  return m;
}

/// Runs P for `steps` global steps with cfg; returns the change of its total momentum over the
/// sum of |m v| at the start (the round-off scale of a free collision's momentum).
inline double momentumDrift(Particles& P, const SolverConfig& cfg, const std::vector<Material>& mats, int steps) {
  RateEvaluator ev(cfg, mats);
  Integrator integ;
  double scale = 0.0;
  const Vec3 p0 = momentum(P, &scale);
  for (int s = 0; s < steps; ++s) integ.step(P, ev, 1.0);
  return (momentum(P) - p0).norm() / scale;
}

/// A scene choice beyond the paper (numerics.KEY): absent from the resolved scene by default,
/// so that the ids of the paper's scenes stay; written where chosen; an unknown value stops the
/// scene naming the field. Returns the scene with `chosen`.
inline Scene expectNumericsChoice(const std::string& key, const std::string& chosen, const std::string& unknown) {
  auto j = smallImpactScene();
  EXPECT_FALSE(parseScene(j).resolved()["numerics"].contains(key)) << "the paper's: ids stay";
  j["numerics"] = {{key, chosen}};
  const Scene s = parseScene(j);
  EXPECT_EQ(s.resolved()["numerics"][key], chosen);
  j["numerics"] = {{key, unknown}};
  try {
    parseScene(j);
    ADD_FAILURE() << "numerics." << key << " = " << unknown << " accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("numerics." + key), std::string::npos) << e.what();
  }
  return s;
}

inline SolverConfig plainConfig(double h, double gravity = 0.0) {
  SolverConfig c;
  c.h = h;
  c.gravity = gravity;
  return c;
}

/// The density rates of a quartz block's particles with the solver configuration cfg.
inline std::vector<double> quartzDensityRates(const Particles& P, const SolverConfig& cfg) {
  RateEvaluator ev(cfg, {quartz()});
  Rates r;
  ev.evaluate(P, r);
  return r.drho;
}

}  // namespace crater::testutil
