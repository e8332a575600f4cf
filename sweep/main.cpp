/// @file main.cpp
/// @brief The `sweep` command: run a study of impacts and look at its results.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "util/config_reader.hpp"
#include "database.hpp"
#include "driver.hpp"
#include "report_tables.hpp"
#include "study_report.hpp"
#include "study.hpp"

using namespace crater;
using namespace crater::sweep;

namespace {

int expandOnly(const std::string& file, const std::vector<std::string>& sets) {
  const StudySpec spec = loadStudy(file, sets);
  const auto pts = expandStudy(spec);
  std::printf("study %s: %zu distinct points\n", spec.name.c_str(), pts.size());
  for (const auto& p : pts) std::printf("  %s  block %d  %s\n", p.id.c_str(), p.block, p.coords.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sweep: run studies of crater simulations and read their results"};
  app.require_subcommand(1);
  std::string study, workdir, sql, format = "table";
  std::vector<std::string> sets;
  RunOptions ro;
  bool quiet = false, no_wait = false;

  auto common = [&](CLI::App* c) {
    c->add_option("study", study, "study file (JSON)")->required()->check(CLI::ExistingFile);
    c->add_option("--workdir", workdir, "results folder (default: beside the study file, named after the study)");
    c->add_option("--set", sets, "override a scene field for every point: FIELD.PATH=VALUE (repeatable)")->allow_extra_args(false);
  };
  auto* run = app.add_subcommand("run", "run the study's points that are not done (resumable)");
  common(run);
  run->add_option("--jobs", ro.jobs, "points run at the same time (local backend)")->check(CLI::Range(1, 1024));
  run->add_option("--threads", ro.threads, "engine threads per point (default: cores / jobs)")->check(CLI::Range(0, 1024));
  run->add_option("--backend", ro.backend, "local or slurm")->check(CLI::IsMember({"local", "slurm"}));
  run->add_option("--partition", ro.partition, "SLURM partition");
  run->add_option("--max-parallel", ro.max_parallel, "SLURM: array tasks running at once (%K)")->check(CLI::Range(0, 100000));
  run->add_option("--cpus-per-task", ro.cpus_per_task, "SLURM: cores per point")->check(CLI::Range(1, 1024));
  run->add_option("--poll", ro.poll_s, "SLURM: seconds between squeue calls")->check(CLI::Range(0.1, 3600.0));
  run->add_flag("--no-wait", no_wait, "SLURM: submit and return; a later sweep run ingests the results");
  run->add_flag("--retry-failed", ro.retry_failed, "run failed points again, with a fresh attempt count");
  run->add_option("--engine", ro.engine, "crater binary (default: beside sweep, or $CRATER_BIN)");
  run->add_flag("--quiet", quiet, "no progress or summary");
  auto* status = app.add_subcommand("status", "done / running / pending / failed, overall and per axis value");
  common(status);
  auto* results = app.add_subcommand("results", "one row per point: swept parameters and crater metrics");
  common(results);
  results->add_option("--format", format, "table, csv or json")->check(CLI::IsMember({"table", "csv", "json"}));
  auto* query = app.add_subcommand("query", "run read-only SQL on the study's database (views: study_points_v, study_metrics)");
  common(query);
  query->add_option("sql", sql, "SQL")->required();
  query->add_option("--format", format, "table, csv, json or md")->check(CLI::IsMember({"table", "csv", "json", "md"}));
  auto* expand = app.add_subcommand("expand", "list the study's distinct points without running anything");
  common(expand);
  std::string table = "runs", figure, out, figures, axis;
  auto* report = app.add_subcommand("report", "a table of the study (runs, scaling, convergence, porosity-poisson, ensemble)");
  common(report);
  report->add_option("--table", table, "runs, scaling, convergence, porosity-poisson or ensemble (replicates pooled)")
      ->check(CLI::IsMember({"runs", "scaling", "convergence", "porosity-poisson", "ensemble"}));
  report->add_option("--format", format, "md, csv, tex or table")->check(CLI::IsMember({"md", "csv", "tex", "table", "json"}));
  report->add_option("--figures", figures, "also write every figure as PNG into this folder");
  report->add_option("--axis", axis, "convergence: the swept field (default: resolution.h or target.radius)");
  auto* plot = app.add_subcommand("plot", "one figure of the study as PNG (matplotlib)");
  common(plot);
  plot->add_option("--figure", figure, "scaling, attenuation, peak-pressure, seismic, sound-speed, profile, tradeoff or ensemble")
      ->required()->check(CLI::IsMember({"scaling", "attenuation", "peak-pressure", "seismic", "sound-speed", "profile", "tradeoff", "ensemble"}));
  plot->add_option("--out", out, "output PNG file")->required();
  plot->add_option("--axis", axis, "tradeoff: the swept field (default: resolution.h or target.radius)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    ViewOptions vo{workdir, sets, format};
    if (*run) {
      ro.workdir = workdir;
      ro.overrides = sets;
      ro.progress = !quiet;
      ro.wait = !no_wait;
      return runStudy(study, ro);
    }
    if (*status) return showStatus(study, vo);
    if (*results) return showResults(study, vo);
    if (*query) return runQuery(study, sql, vo);
    if (*expand) return expandOnly(study, sets);
    if (*report) {
      if (format == "table") vo.format = "md";
      if (report->count("--format")) vo.format = format;
      return runReport(study, table, vo, figures, axis);
    }
    if (*plot) return runPlot(study, figure, out, vo, axis);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "sweep: error: %s\n", e.what());
    return 2;
  } catch (const db::DbError& e) {
    std::fprintf(stderr, "sweep: database error: %s\n", e.what());
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sweep: failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
