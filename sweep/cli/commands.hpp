#pragma once
/// @file commands.hpp
/// @brief The subcommands of `sweep`, each an options struct with a setup (its CLI11 options)
/// and a run function (CLI11's subcommands-in-files pattern). A run function returns the exit
/// status; bad input throws SceneError (exit 2, one line).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "driver.hpp"
#include "report/points.hpp"

namespace crater::sweep::cli {

/// What every subcommand takes: the study file, --workdir, --set.
struct StudyArgs {
  std::string study;
  ViewOptions view;
};
void addStudyArgs(CLI::App* c, StudyArgs& a);

struct RunArgs : StudyArgs {
  RunOptions run;
  bool quiet = false, no_wait = false;
};
void setupRun(CLI::App& app, RunArgs& a);
int runRun(RunArgs& a);

void setupStatus(CLI::App& app, StudyArgs& a);
int runStatus(const StudyArgs& a);

void setupResults(CLI::App& app, StudyArgs& a);
int runResults(const StudyArgs& a);

struct QueryArgs : StudyArgs {
  std::string sql;
  double timeout_s = 30.0;  ///< a statement still running after this is stopped (0: no limit)
  long limit = 1000;        ///< rows printed at most (0: all)
};
void setupQuery(CLI::App& app, QueryArgs& a);
int runQuery(const QueryArgs& a);

void setupExpand(CLI::App& app, StudyArgs& a);
int runExpand(const StudyArgs& a);

struct ReportArgs : StudyArgs {
  std::string table = "runs", figures, axis;
  bool html = false;  ///< the study's page (html_report.hpp) instead of one table
  std::string out;    ///< where the page goes (default: report.html in the work folder)
};
void setupReport(CLI::App& app, ReportArgs& a);
int runReport(const ReportArgs& a);

struct PlotArgs : StudyArgs {
  std::string figure, out, axis;
  std::string image_format;  ///< png or svg ("": from --out's extension, else png)
};
void setupPlot(CLI::App& app, PlotArgs& a);
int runPlot(const PlotArgs& a);

/// "a, b or c" of a list of names (help texts).
std::string nameList(const std::vector<std::string>& names);

}  // namespace crater::sweep::cli
