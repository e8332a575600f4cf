/// @file report_command.cpp
/// @brief `sweep report` (a table of the study, optionally every figure) and `sweep plot` (one
/// figure), from the study's database.
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "report/figures.hpp"
#include "report/report_tables.hpp"

namespace crater::sweep::cli {

void setupReport(CLI::App& app, ReportArgs& a) {
  std::string help = "a table of the study: ";
  for (const auto& k : reportTables()) help += std::string(k.name) + " (" + k.help + "); ";
  auto* c = app.add_subcommand("report", "a table of the study (" + nameList(reportTableNames()) + ")");
  addStudyArgs(c, a);
  a.view.format = "md";
  c->add_option("--table", a.table, help)->check(CLI::IsMember(reportTableNames()));
  c->add_option("--format", a.view.format, nameList(tableFormats()) + " (default md)")->check(CLI::IsMember(tableFormats()));
  c->add_option("--figures", a.figures, "also write every figure as PNG into this folder");
  c->add_option("--axis", a.axis, "convergence: the swept field (default: resolution.h or target.radius)");
}

int runReport(const ReportArgs& a) {
  const auto pts = loadPoints(a.study, a.view);
  std::cout << reportTable(a.table, pts, a.axis).render(a.view.format);
  if (a.figures.empty()) return 0;
  std::filesystem::create_directories(a.figures);
  for (const auto& f : figureNames())
    if (drawFigure(figureData(f, pts, a.axis), a.figures + "/" + f + ".png") != 0) return 1;
  return 0;
}

void setupPlot(CLI::App& app, PlotArgs& a) {
  std::string help;
  for (const auto& k : figures()) help += std::string(k.name) + " (" + k.help + "); ";
  auto* c = app.add_subcommand("plot", "one figure of the study as PNG (matplotlib): " + nameList(figureNames()));
  addStudyArgs(c, a);
  c->add_option("--figure", a.figure, help)->required()->check(CLI::IsMember(figureNames()));
  c->add_option("--out", a.out, "output PNG file")->required();
  c->add_option("--axis", a.axis, "tradeoff: the swept field (default: resolution.h or target.radius)");
}

int runPlot(const PlotArgs& a) { return drawFigure(figureData(a.figure, loadPoints(a.study, a.view), a.axis), a.out); }

}  // namespace crater::sweep::cli
