// Physics: an unstruck lithostatic target stays quiet (issue 2: 3d, h = 0.5 cm, 50 ms).
#include <gtest/gtest.h>

#include <cstdio>

#include "run/simulation.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
void expectQuiet(nlohmann::json j, const char* label) {
  j["projectile"] = nullptr;
  j["run"]["end_time"] = 0.05;
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  sim.resetWatch();
  sim.runUntil(0.05, false);
  const auto& w = sim.watch();
  std::printf("[%s] unstruck target over 50 ms: max speed %.3g m/s, max acceleration %.3g m/s^2 (%.3g g), %ld steps, "
              "settle %.3g s\n", label, w.max_speed_target, w.max_accel_target, w.max_accel_target / 9.8, sim.steps(),
              sim.settleTime());
  EXPECT_LT(w.max_speed_target, 0.01);       // aim: under 1 cm/s
  EXPECT_LT(w.max_accel_target, 0.1 * 9.8);  // aim: under 0.1 g
}
}  // namespace

TEST(QuietTarget, ThreeDLithostaticTargetStaysQuiet) { expectQuiet(testutil::smallImpactScene(), "3d"); }

// Before the r-z strain rate carried the weights of the r-weighted momentum sum this reached
// 7.8 g (measured); the same threshold as in 3d applies.
TEST(QuietTarget, RZLithostaticTargetStaysQuiet) {
  auto j = testutil::smallImpactScene();
  j["geometry"] = "rz";
  expectQuiet(j, "rz");
}
