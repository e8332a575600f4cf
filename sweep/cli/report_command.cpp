/// @file report_command.cpp
/// @brief `sweep report` (a table of the study, optionally every figure) and `sweep plot` (one
/// figure), from the study's database.
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "report/figures.hpp"
#include "report/html_report.hpp"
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
  c->add_flag("--html", a.html, "write the study's page instead: status, every table and figure that applies, "
                                "links to each point's files (one self-contained HTML file)");
  c->add_option("--out", a.out, "--html: the page's file (default: report.html in the study's work folder)");
}

int runReport(const ReportArgs& a) {
  if (a.html) {
    std::cout << writeHtmlReport(a.study, a.view, a.out) << "\n";
    return 0;
  }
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
  auto* c = app.add_subcommand("plot", "one figure of the study as PNG or SVG (matplotlib): " + nameList(figureNames()));
  addStudyArgs(c, a);
  c->add_option("--figure", a.figure, help)->required()->check(CLI::IsMember(figureNames()));
  c->add_option("--out", a.out, "output file")->required();
  c->add_option("--format", a.image_format, "png or svg (default: from --out's extension, else png)")
      ->check(CLI::IsMember({"png", "svg"}));
  c->add_option("--axis", a.axis, "tradeoff: the swept field (default: resolution.h or target.radius)");
}

int runPlot(const PlotArgs& a) {
  const std::string ext = std::filesystem::path(a.out).extension().string();
  const std::string format = !a.image_format.empty() ? a.image_format : ext == ".svg" ? "svg" : "png";
  return drawFigure(figureData(a.figure, loadPoints(a.study, a.view), a.axis), a.out, format);
}

}  // namespace crater::sweep::cli
