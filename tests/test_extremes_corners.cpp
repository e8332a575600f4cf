// Physics: short versions of every point of studies/extremes.json (1000 m/s; porosity 0.3/0.5;
// Poisson 0.027/0.4; both sands; h = 0.773 and 0.258 cm) stay numerically stable: no NaN
// (Simulation::step throws on one), the energy budget closed within 5% of the impact energy,
// no internal energy below the stored elastic energy (Simulation::energyDeficit), no sand
// leaving through the container, and no collapse of the time step. The fine points use a 4 cm
// target so that the test stays short; the full study is run by `sweep run
// studies/extremes.json` (docs/validation.md). A collapsed step and a non-finite state name
// their particles.
#include <gtest/gtest.h>

#include "util/config_reader.hpp"
#include "run/simulation.hpp"
#include "study.hpp"
#include "test_support.hpp"

#include <stdexcept>

using namespace crater;

TEST(ExtremesCorners, EveryCornerIsStableOverItsFirstMilliseconds) {
  const auto spec = sweep::loadStudy(std::string(CRATERLAB_SOURCE_DIR) + "/studies/extremes.json");
  const auto points = sweep::expandStudy(spec);
  ASSERT_EQ(points.size(), 12u);
  for (const auto& p : points) {
    nlohmann::json scene = p.scene;
    const bool fine = scene["resolution"]["h"].get<double>() < 0.005;
    scene["run"]["end_time"] = fine ? 0.0005 : 0.003;
    if (fine) scene["target"]["radius"] = 0.04;
    // The collapse criterion below is the global step's (one step for all: a collapse shows as
    // dt_min far below dt_max); individual steps span power-of-two bins by design.
    scene["numerics"]["time_steps"] = "global";
    Simulation sim(parseScene(scene));
    sim.prepareTarget();
    sim.strike();
    sim.resetWatch();
    const std::string what = p.coords.dump() + (fine ? " (fine)" : "");
    ASSERT_NO_THROW(sim.runUntil(scene["run"]["end_time"].get<double>(), false)) << what;
    EXPECT_LT(sim.energyError(), 0.05) << what;
    // No motion drawn from energy the run never had (crater run's instability warning).
    EXPECT_LE(sim.energyDeficit(), sim.energyError()) << what;
    EXPECT_EQ(sim.watch().escaped_max, 0) << what;
    EXPECT_EQ(sim.escapedParticles(), 0) << what;
    EXPECT_GT(sim.watch().dt_min, 0.1 * sim.watch().dt_max) << what;
    std::printf("%s: %zu particles, %ld steps, energy error %.3g%%, deficit %.3g%%, dt %.3g..%.3g s\n", what.c_str(),
                sim.particles().size(), sim.steps(), 100 * sim.energyError(), 100 * sim.energyDeficit(),
                sim.watch().dt_min, sim.watch().dt_max);
  }
}

// A run whose time step collapses names the particle that set it, where it is and how it
// moves, so that the user sees a lone runaway particle (a jet, an escaped ring) at once.
TEST(ExtremesCorners, ACollapsedStepNamesTheParticleThatSetIt) {
  auto j = testutil::smallImpactScene(0.04, 0.005, 0.001);
  j["geometry"] = "rz";
  j["run"]["settle_time"] = 0.0;
  j["numerics"]["time_steps"] = "global";
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  // Two sand particles flung together a metre above the target, alone: their Courant step
  // h / (h |div v|) is far below 1e-14 s, and nothing else is near them.
  Particles& P = sim.particles();
  std::vector<size_t> sand;
  for (size_t i = 0; i < P.size() && sand.size() < 2; ++i)
    if (P.body[i] == kTarget && !P.fixed[i]) sand.push_back(i);
  P.x[sand[0]] = Eigen::Vector3d(0.02, 0.0, 1.0);
  P.x[sand[1]] = Eigen::Vector3d(0.02, 0.0, 1.002);
  P.v[sand[0]] = Eigen::Vector3d(0.0, 0.0, 1e13);
  P.v[sand[1]] = Eigen::Vector3d(0.0, 0.0, -1e13);
  try {
    sim.step(1e-6);
    FAIL() << "the step did not collapse";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    std::printf("%s\n", msg.c_str());
    EXPECT_NE(msg.find("time step collapsed"), std::string::npos);
    const bool named = msg.find("particle " + std::to_string(P.id[sand[0]]) + "'s (target, x = 0.02, 0, 1") !=
                           std::string::npos ||
                       msg.find("particle " + std::to_string(P.id[sand[1]]) + "'s (target, x = 0.02, 0, 1") !=
                           std::string::npos;
    EXPECT_TRUE(named) << msg;
  }
}

TEST(ExtremesCorners, ANonFiniteStateNamesHowManyParticlesAndTheFirst) {
  // One sand particle alone a metre above the target with a non-finite velocity: the step
  // stops, and says that one particle went, which one, and where it was.
  auto j = testutil::smallImpactScene();
  j["numerics"]["time_steps"] = "global";
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  Particles& P = sim.particles();
  size_t k = 0;
  while (P.body[k] != kTarget || P.fixed[k]) ++k;
  P.x[k] = Eigen::Vector3d(0.02, 0.0, 1.0);
  P.v[k] = Eigen::Vector3d(0.0, 0.0, std::nan(""));
  try {
    sim.step(1e-6);
    FAIL() << "a non-finite state went on";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    std::printf("%s\n", msg.c_str());
    EXPECT_NE(msg.find("non-finite particle state"), std::string::npos) << msg;
    EXPECT_NE(msg.find(": 1 particle(s), the first particle " + std::to_string(P.id[k]) + " (target, x = 0.02, 0, "),
              std::string::npos)
        << msg;
  }
}
