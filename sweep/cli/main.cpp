/// @file main.cpp
/// @brief The `sweep` command: run a study of impacts and look at its results.
#include <cstdio>

#include "cli/commands.hpp"
#include "database.hpp"
#include "util/config_reader.hpp"

using namespace crater;
using namespace crater::sweep;

int main(int argc, char** argv) {
  CLI::App app{"sweep: run studies of crater simulations and read their results"};
  app.require_subcommand(1);
  cli::RunArgs run;
  cli::StudyArgs status, results, expand;
  cli::QueryArgs query;
  cli::ReportArgs report;
  cli::PlotArgs plot;
  cli::setupRun(app, run);
  cli::setupStatus(app, status);
  cli::setupResults(app, results);
  cli::setupQuery(app, query);
  cli::setupExpand(app, expand);
  cli::setupReport(app, report);
  cli::setupPlot(app, plot);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (app.got_subcommand("run")) return cli::runRun(run);
    if (app.got_subcommand("status")) return cli::runStatus(status);
    if (app.got_subcommand("results")) return cli::runResults(results);
    if (app.got_subcommand("query")) return cli::runQuery(query);
    if (app.got_subcommand("expand")) return cli::runExpand(expand);
    if (app.got_subcommand("report")) return cli::runReport(report);
    if (app.got_subcommand("plot")) return cli::runPlot(plot);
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
