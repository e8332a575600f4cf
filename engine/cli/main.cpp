/// @file main.cpp
/// @brief The `crater` command: run one scene, plan one, or print granular sound speeds.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "cli/commands.hpp"
#include "util/config_reader.hpp"

using namespace crater;

int main(int argc, char** argv) {
  // OpenMP threads that wait at the end of a loop spin only briefly (1000 polls), then sleep: on a
  // shared machine long-spinning threads take the cores from the ones still working, and fully
  // passive ones pay a wake-up at every loop (docs/performance.md, threads). libgomp reads the
  // setting when it loads, so it is set and the program started again; a setting the user gave
  // (GOMP_SPINCOUNT or OMP_WAIT_POLICY) is kept.
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT") && !std::getenv("CRATERLAB_NO_REEXEC")) {
    setenv("GOMP_SPINCOUNT", "1000", 1);
    setenv("CRATERLAB_NO_REEXEC", "1", 1);
    execv("/proc/self/exe", argv);  // returns only if it failed: then go on spinning
  }
  CLI::App app{"crater: elastic-plastic SPH impacts into sand"};
  app.require_subcommand(1);
  cli::RunOptions run;
  cli::PlanOptions plan;
  cli::SoundSpeedOptions sound;
  cli::setupRun(app, run);
  cli::setupPlan(app, plan);
  cli::setupSoundSpeed(app, sound);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (app.got_subcommand("run")) return cli::runRun(run);
    if (app.got_subcommand("plan")) return cli::runPlan(plan);
    if (app.got_subcommand("sound-speed")) return cli::runSoundSpeed(sound);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "crater: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crater: failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
