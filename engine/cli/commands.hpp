#pragma once
/// @file commands.hpp
/// @brief The subcommands of `crater`, each an options struct with a setup (its CLI11 options)
/// and a run function (CLI11's subcommands-in-files pattern). A run function returns the exit
/// status; bad input throws SceneError (exit 2, one line).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace crater::cli {

struct RunOptions {
  std::string scene, out;
  int threads = 0;
  std::vector<std::string> set;
  bool quiet = false;
  bool resume = false;
  bool allow_small_target = false;
  double max_particles = 0;  ///< 0: from the scene (run.max_particles) or the machine's memory
};
void setupRun(CLI::App& app, RunOptions& o);
int runRun(const RunOptions& o);

struct PlanOptions {
  std::string scene;
  std::vector<std::string> set;
  bool allow_small_target = false;
  double max_particles = 0;
  bool json = false;
};
void setupPlan(CLI::App& app, PlanOptions& o);
int runPlan(const PlanOptions& o);

struct SoundSpeedOptions {
  std::string material;
  double porosity = 0.4, poisson = 0.25, pressure = 0.0;
  bool json = false;
};
void setupSoundSpeed(CLI::App& app, SoundSpeedOptions& o);
int runSoundSpeed(const SoundSpeedOptions& o);

/// The scene's --set overrides, with --allow-small-target and --max-particles among them.
std::vector<std::string> sceneOverrides(const std::vector<std::string>& set, bool allow_small_target,
                                        double max_particles);

}  // namespace crater::cli
