/// @file main.cpp
/// @brief The `crater` command: run one scene, plan one, or print granular sound speeds.
#include <cstdio>
#include <exception>

#include "cli/commands.hpp"
#include "util/config_reader.hpp"

using namespace crater;

int main(int argc, char** argv) {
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
