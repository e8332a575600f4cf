/// @file run_command.cpp
/// @brief `sweep run`: run the study's points that are not done (resumable), locally or on SLURM.
#include "cli/commands.hpp"

namespace crater::sweep::cli {

std::string nameList(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? (i + 1 == names.size() ? " or " : ", ") : "") + names[i];
  return s;
}

void addStudyArgs(CLI::App* c, StudyArgs& a) {
  c->add_option("study", a.study, "study file (JSON)")->required()->check(CLI::ExistingFile);
  c->add_option("--workdir", a.view.workdir, "results folder (default: beside the study file, named after the study)");
  c->add_option("--set", a.view.overrides, "override a scene field for every point: FIELD.PATH=VALUE (repeatable)")
      ->allow_extra_args(false);
}

void setupRun(CLI::App& app, RunArgs& a) {
  auto* c = app.add_subcommand("run", "run the study's points that are not done (resumable)");
  addStudyArgs(c, a);
  RunOptions& r = a.run;
  c->add_option("--jobs", r.jobs, "points run at the same time (local backend; default: cores / threads, one thread each, at most the points to run)")->check(CLI::Range(1, 1024));
  c->add_option("--threads", r.threads, "engine threads per point (default: cores / jobs)")->check(CLI::Range(0, 1024));
  c->add_option("--backend", r.backend, "local or slurm")->check(CLI::IsMember({"local", "slurm"}));
  c->add_option("--partition", r.partition, "SLURM partition");
  c->add_option("--max-parallel", r.max_parallel, "SLURM: array tasks running at once (%K)")->check(CLI::Range(0, 100000));
  c->add_option("--cpus-per-task", r.cpus_per_task, "SLURM: cores per point")->check(CLI::Range(1, 1024));
  c->add_option("--poll", r.poll_s, "SLURM: seconds between squeue calls")->check(CLI::Range(0.1, 3600.0));
  c->add_flag("--no-wait", a.no_wait, "SLURM: submit and return; a later sweep run ingests the results");
  c->add_flag("--retry-failed", r.retry_failed, "run failed points again, with a fresh attempt count");
  c->add_option("--engine", r.engine, "crater binary (default: beside sweep, or $CRATER_BIN)");
  c->add_flag("--quiet", a.quiet, "no progress or summary");
}

int runRun(RunArgs& a) {
  a.run.workdir = a.view.workdir;
  a.run.overrides = a.view.overrides;
  a.run.progress = !a.quiet;
  a.run.wait = !a.no_wait;
  return runStudy(a.study, a.run);
}

}  // namespace crater::sweep::cli
