/// @file plan_command.cpp
/// @brief `crater plan`: what a scene will cost and whether `crater run` accepts it.
#include <cmath>
#include <iostream>

#include "cli/commands.hpp"
#include "scene/crater_plan.hpp"

namespace crater::cli {

std::vector<std::string> sceneOverrides(const std::vector<std::string>& set, bool allow_small_target,
                                        double max_particles) {
  std::vector<std::string> all = set;
  if (allow_small_target) all.push_back("run.allow_small_target=true");
  if (max_particles > 0) all.push_back("run.max_particles=" + std::to_string(std::llround(max_particles)));
  return all;
}

void setupPlan(CLI::App& app, PlanOptions& o) {
  auto* c = app.add_subcommand("plan", "predicted crater, target-size and resolution checks, particles and cost");
  c->add_option("scene", o.scene, "scene file (JSON)")->required()->check(CLI::ExistingFile);
  c->add_option("--set", o.set, "override a scene field: FIELD.PATH=VALUE (repeatable)")->allow_extra_args(false);
  c->add_flag("--allow-small-target", o.allow_small_target, "plan a target below 1.5 x the predicted crater");
  c->add_option("--max-particles", o.max_particles, "the particle limit to plan against (default: from memory)")
      ->check(CLI::Range(1.0, 1e15));
  c->add_flag("--json", o.json, "print JSON");
}

int runPlan(const PlanOptions& o) {
  // A target too small for the predicted crater is planned anyway (that is what the plan is
  // for); the plan says that `crater run` would refuse it.
  Scene s = readScene(sceneJson(o.scene, sceneOverrides(o.set, o.allow_small_target, o.max_particles)));
  resolveScene(s);
  const bool refused = !s.run.allow_small_target && !smallTargetProblem(s).empty();
  Scene checked = s;
  checked.run.allow_small_target = true;
  checked.run.max_particles = 1000000000000000L;  // the plan shows the count and the limit
  checkScene(checked);  // every other problem is an error
  nlohmann::json plan = planScene(s);
  plan["checks"][0]["crater_run_refuses"] = refused;
  if (o.json)
    std::cout << plan.dump(2) << "\n";
  else
    std::cout << o.scene << ":\n" << describePlan(plan);
  return 0;
}

}  // namespace crater::cli
