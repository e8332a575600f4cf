#pragma once
/// @file run_test_support.hpp
/// @brief Whole-run checks shared by the physics tests: bit-identical particle states, and a
/// run killed after a checkpoint and resumed against the uninterrupted one.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "run/simulation.hpp"

namespace crater::testutil {

/// The bytes of every field of the particle registry (Particles::kFieldNames), in its order.
inline std::vector<std::string> fieldBytes(const Particles& P) {
  std::vector<std::string> out;
  P.forEachField([&](size_t, const auto& f) {
    out.emplace_back(reinterpret_cast<const char*>(f.data()), f.size() * sizeof(f[0]));
  });
  return out;
}

/// Every field of the particle registry equal, byte for byte.
inline void expectSameState(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  const auto fa = fieldBytes(a), fb = fieldBytes(b);
  for (size_t k = 0; k < fa.size(); ++k) EXPECT_TRUE(fa[k] == fb[k]) << "field " << Particles::kFieldNames[k] << " differs";
}

/// An unstruck target (scene j without its projectile), settled, watched over 50 ms: its
/// largest speed and acceleration below 1 cm/s and 0.1 g (issue 2's bounds).
inline void expectQuiet(nlohmann::json j, const std::string& label) {
  j["projectile"] = nullptr;
  j["run"]["end_time"] = 0.05;
  Simulation sim(parseScene(j));
  sim.prepareTarget();
  sim.strike();
  sim.resetWatch();
  sim.runUntil(0.05, false);
  const auto& w = sim.watch();
  std::printf("[%s] unstruck target over 50 ms: %zu particles, max speed %.3g m/s, max acceleration %.3g m/s^2 "
              "(%.3g g), %ld steps, settle %.3g s\n", label.c_str(), sim.particles().size(), w.max_speed_target,
              w.max_accel_target, w.max_accel_target / 9.8, sim.steps(), sim.settleTime());
  EXPECT_LT(w.max_speed_target, 0.01);
  EXPECT_LT(w.max_accel_target, 0.1 * 9.8);
}

/// Settle, strike and run scene s to t.
inline Simulation runScene(const Scene& s, double t) {
  Simulation sim(s);
  sim.prepareTarget();
  sim.strike();
  sim.runUntil(t, false);
  return sim;
}

/// A run that saves checkpoints every s.run.checkpoint_steps steps and "dies" at t_kill,
/// resumed from its last checkpoint and run to t_end, against `whole` (the same scene run to
/// t_end without a stop): the same steps and the same state, bit for bit.
inline void expectResumeIsBitIdentical(const Scene& s, double t_kill, double t_end, const Simulation& whole,
                                       const std::string& name) {
  const std::string file = (std::filesystem::temp_directory_path() / (name + "_ckpt.bin")).string();
  Simulation first(s);
  first.prepareTarget();
  first.strike();
  first.setCheckpointFile(file);
  first.runUntil(t_kill, false);
  // The last checkpoint must be of a step the whole run took too (not the one cut to land on t_kill).
  ASSERT_NE(first.steps() % s.run.checkpoint_steps, 0) << "choose another stopping time";
  Simulation second(s);
  ASSERT_TRUE(second.loadCheckpoint(file));
  EXPECT_LT(second.time(), t_kill);
  second.runUntil(t_end, false);
  std::filesystem::remove(file);
  EXPECT_EQ(second.steps(), whole.steps());
  expectSameState(second.particles(), whole.particles());
}

}  // namespace crater::testutil
