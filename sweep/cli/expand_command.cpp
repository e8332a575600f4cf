/// @file expand_command.cpp
/// @brief `sweep expand`: the study's distinct points, without running anything.
#include <cstdio>

#include "cli/commands.hpp"

namespace crater::sweep::cli {

void setupExpand(CLI::App& app, StudyArgs& a) {
  addStudyArgs(app.add_subcommand("expand", "list the study's distinct points without running anything"), a);
}

int runExpand(const StudyArgs& a) {
  const StudySpec spec = loadStudy(a.study, a.view.overrides);
  const auto pts = expandStudy(spec);
  std::printf("study %s: %zu distinct points\n", spec.name.c_str(), pts.size());
  for (const auto& p : pts) std::printf("  %s  block %d  %s\n", p.id.c_str(), p.block, p.coords.dump().c_str());
  return 0;
}

}  // namespace crater::sweep::cli
