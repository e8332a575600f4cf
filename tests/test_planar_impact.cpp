// Physics: a planar impact against its exact solution. A polycarbonate slab strikes a sand
// column at rest (periodic sides, no gravity, 100 m/s); one shock runs into each body. The
// sand's shock speed, the particle velocity behind it and the longitudinal stress there (the
// contact stress) must match the Rankine-Hugoniot solution of the model's laws
// (engine/materials/planar_impact.hpp): with the Gaussian cut at 3h (kernel moment 1 - 1e-3)
// the exact one; at the default 2h the one whose pair sums carry the lattice's kernel moment
// kappa = 0.849 (the cut-off's effect that the P-wave test measures too). The pressure alone
// is path dependent: the numerical overshoot at the front loads the deviatoric stress to the
// yield surface at a higher pressure, and it unloads elastically below it behind the front.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>

#include "sph/block_integrator.hpp"
#include "sph/integrator.hpp"
#include "materials/planar_impact.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {

constexpr double kKappa2h = 0.849;  ///< gradient moment of the 2h-truncated Gaussian on the lattice

Material glass() { return MaterialLibrary::builtin().resolve("glass", 0.4, 0.25, "test"); }

/// Mean state of one start layer of particles (lateral means: the problem is one-dimensional).
struct Layer {
  double z = 0, p = 0, vz = 0, szz = 0;
  int n = 0;
};

struct Measured {
  double front = 0;  ///< depth of the sand's shock front (where p crosses half the shocked value) [m]
  double p = 0, vz = 0, szz = 0;  ///< sand behind its shock, 1 cm from the contact and 2 cm from the front
  double slab_vz = 0;             ///< slab 1 to 3 cm above the contact
};

class PlanarRun {
 public:
  static constexpr double kH = 0.001;
  static constexpr int kNxy = 6, kSandLayers = 150, kSlabLayers = 60;  // 15 cm of sand, a 6 cm slab

  PlanarRun(const Material& sand, double speed, double support, bool individual)
      : sand_(sand), pc_(testutil::polycarbonate()), individual_(individual) {
    const double L = kNxy * kH;
    testutil::addBlock(P_, kNxy, kNxy, kSandLayers, kH, Vec3(-0.5 * L, -0.5 * L, -kSandLayers * kH),
                       sand_.granular.rho0(), Vec3::Zero(), 0);
    testutil::addBlock(P_, kNxy, kNxy, kSlabLayers, kH, Vec3(-0.5 * L, -0.5 * L, 0.0), pc_.elastic.rho_ref,
                       Vec3(0, 0, -speed), 1, kProjectile);
    for (size_t i = 0; i < P_.size(); ++i)
      if (P_.x[i].z() < -(kSandLayers - 3) * kH) P_.fixed[i] = 1;  // the floor
    SolverConfig cfg = testutil::plainConfig(kH);
    cfg.support = support;
    cfg.ghosts = {{GhostRule::Periodic, 0, -0.5 * L, 0.5 * L}, {GhostRule::Periodic, 1, -0.5 * L, 0.5 * L}};
    ev_ = std::make_unique<RateEvaluator>(cfg, std::vector<Material>{sand_, pc_});
  }
  const Material& projectileMaterial() const { return pc_; }

  void runTo(double t_end) {
    while (t_ < t_end * (1 - 1e-12))
      t_ += individual_ ? blocks_.cycle(P_, *ev_, t_end - t_) : integ_.step(P_, *ev_, t_end - t_);
  }

  /// The front, and with `behind` the states behind the two shocks.
  Measured measure(double p_shock, bool behind) const {
    Measured m;
    const auto sand = layers(kTarget);  // by start layer, 0 the deepest
    for (auto it = sand.rbegin(); std::next(it) != sand.rend(); ++it) {
      const Layer &a = it->second, &b = std::next(it)->second;
      if (a.p >= 0.5 * p_shock && b.p < 0.5 * p_shock) {
        m.front = -(a.z + (a.p - 0.5 * p_shock) / (a.p - b.p) * (b.z - a.z));
        break;
      }
    }
    if (!behind) return m;
    int n = 0;
    for (const auto& [k, L] : sand)
      if (-L.z > 0.01 && -L.z < m.front - 0.02) { m.p += L.p; m.vz += L.vz; m.szz += L.szz; ++n; }
    EXPECT_GT(n, 5);
    m.p /= n; m.vz /= n; m.szz /= n;
    n = 0;
    for (const auto& [k, L] : layers(kProjectile))
      if (L.z > 0.01 && L.z < 0.03) { m.slab_vz += L.vz; ++n; }
    m.slab_vz /= n;
    return m;
  }

 private:
  Material sand_, pc_;
  Particles P_;
  std::unique_ptr<RateEvaluator> ev_;
  bool individual_;
  Integrator integ_;
  BlockIntegrator blocks_;
  double t_ = 0.0;

  std::map<int, Layer> layers(Body b) const {
    std::map<int, Layer> out;
    const int per = kNxy * kNxy;
    const Material& mat = b == kTarget ? sand_ : pc_;
    for (size_t i = 0; i < P_.size(); ++i) {
      if (P_.body[i] != b) continue;
      Layer& L = out[int(P_.id[i]) / per];
      L.z += P_.x[i].z();
      L.p += mat.pressure(P_.rho[i]);
      L.vz += P_.v[i].z();
      L.szz += P_.S[i](2, 2);
      ++L.n;
    }
    for (auto& [k, L] : out) { L.z /= L.n; L.p /= L.n; L.vz /= L.n; L.szz /= L.n; }
    return out;
  }
};

struct Comparison {
  double shock_speed, particle_velocity, slab_velocity, stress, pressure;  ///< measured / predicted
};

/// Run the planar impact and compare it with the solution for kernel moment `kappa`.
Comparison strike(const char* name, const Material& sand, double support, double kappa, bool individual = false) {
  const double speed = 100.0, t1 = 25e-6, t2 = 50e-6;
  PlanarRun run(sand, speed, support, individual);
  const PlanarImpactSolution sol = planarImpact(run.projectileMaterial(), sand, speed, kappa);
  EXPECT_TRUE(sol.single_shock_exact);  // the slab stays elastic at 100 m/s
  run.runTo(t1);
  const Measured a = run.measure(sol.target.pressure, false);
  run.runTo(t2);
  const Measured b = run.measure(sol.target.pressure, true);
  const ShockState& s = sol.target;
  Comparison c;
  c.shock_speed = (b.front - a.front) / (t2 - t1) / s.shock_speed;
  c.particle_velocity = -b.vz / s.particle_velocity;
  c.slab_velocity = -b.slab_vz / s.particle_velocity;
  c.stress = (b.p - b.szz) / s.stress;
  c.pressure = b.p / s.pressure;
  std::printf("%s%s, support %gh, kappa %.3f: shock speed %.1f m/s (%.4f of %.1f), particle velocity %.2f m/s (%.4f), "
              "slab %.4f, longitudinal stress %.2f MPa (%.4f of %.2f), pressure %.2f MPa (%.4f)\n",
              name, individual ? " (individual steps)" : "", support, kappa, c.shock_speed * s.shock_speed, c.shock_speed, s.shock_speed, -b.vz,
              c.particle_velocity, c.slab_velocity, (b.p - b.szz) / 1e6, c.stress, s.stress / 1e6, b.p / 1e6,
              c.pressure);
  return c;
}

void expectMatch(const Comparison& c, double speed_tol) {
  EXPECT_NEAR(c.shock_speed, 1.0, speed_tol);
  EXPECT_NEAR(c.particle_velocity, 1.0, 0.015);
  EXPECT_NEAR(c.slab_velocity, 1.0, 0.015);  // the contact moves at one velocity
  EXPECT_NEAR(c.stress, 1.0, 0.015);
  EXPECT_NEAR(c.pressure, 1.0, 0.05);
}

}  // namespace

// The exact solution itself: the jump conditions hold, and the numbers an independent
// calculation gives (docs/model.md 3 and 4; docs/validation.md, "Planar impact").
TEST(PlanarImpact, ExactSolutionSatisfiesTheJumpConditions) {
  const Material sand = testutil::quartz(), pc = testutil::polycarbonate();
  const PlanarImpactSolution s = planarImpact(pc, sand, 100.0);
  const double rho0 = sand.granular.rho0();
  EXPECT_NEAR(s.target.particle_velocity + s.projectile.particle_velocity, 100.0, 1e-9);
  EXPECT_NEAR(s.target.stress, s.projectile.stress, 1e-6 * s.target.stress);
  EXPECT_NEAR(s.target.stress, rho0 * s.target.shock_speed * s.target.particle_velocity, 1e-9 * s.target.stress);
  EXPECT_NEAR(s.target.compression, s.target.shock_speed / (s.target.shock_speed - s.target.particle_velocity), 1e-12);
  EXPECT_TRUE(s.target.yielded);  // Drucker-Prager caps |S_zz| at (2/sqrt 3) f p
  EXPECT_NEAR(s.target.deviatoric, 2.0 / std::sqrt(3.0) * 0.63 * s.target.pressure, 1e-6 * s.target.pressure);
  EXPECT_NEAR(s.target.particle_velocity, 46.63, 0.01);
  EXPECT_NEAR(s.target.pressure / 1e6, 50.80, 0.01);
  EXPECT_NEAR(s.target.shock_speed, 1425.6, 0.1);
  EXPECT_TRUE(s.single_shock_exact);
  // At 200 m/s the slab yields (|S_zz| would pass 2 Y / sqrt 3 = 76 MPa): two waves, not one.
  EXPECT_FALSE(planarImpact(pc, sand, 200.0).single_shock_exact);
}

TEST(PlanarImpact, SandShockMatchesTheExactSolutionAt3h) {
  expectMatch(strike("quartz", testutil::quartz(), 3.0, 1.0), 0.025);
  expectMatch(strike("glass", glass(), 3.0, 1.0), 0.025);
}

TEST(PlanarImpact, DefaultCutoffSlowsTheShockAsItsKernelMomentPredicts) {
  for (const auto& [name, sand] : {std::pair<const char*, Material>{"quartz", testutil::quartz()}, {"glass", glass()}}) {
    expectMatch(strike(name, sand, 2.0, kKappa2h), 0.035);
    const PlanarImpactSolution exact = planarImpact(testutil::polycarbonate(), sand, 100.0);
    const PlanarImpactSolution cut = planarImpact(testutil::polycarbonate(), sand, 100.0, kKappa2h);
    EXPECT_LT(cut.target.shock_speed, 0.87 * exact.target.shock_speed);  // the 2h shock is 14-15% slow
  }
}

// Individual time steps (block_integrator.hpp) give the exact shock too.
TEST(PlanarImpact, IndividualStepsGiveTheExactShock) {
  expectMatch(strike("quartz", testutil::quartz(), 3.0, 1.0, true), 0.025);
}
