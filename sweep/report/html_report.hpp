#pragma once
/// @file html_report.hpp
/// @brief `sweep report STUDY --html`: one self-contained page per study (inline CSS, figures
/// as SVG data URIs, no network, no framework): what ran and on what, the status of every point
/// with the reason of each failure, every table and figure that applies to the study, and each
/// point's parameters with relative links to its files. Reads the study's database only, like
/// the other reports (the links point at the work folder's files; the page does not read them).
#include <string>
#include <vector>

#include "report/points.hpp"

namespace crater::sweep {

/// What the page shows, gathered from the database.
struct HtmlReportInput {
  StudySpec spec;
  std::vector<db::PointState> states;  ///< every point of the study, in expansion order
  std::vector<PointData> done;         ///< the finished ones (loadPoints)
  std::string points_href;             ///< the point folders relative to the page ("points")
  bool figures = true;                 ///< draw the figures (matplotlib); off in unit tests
};

/// The tables that apply to a study (report_tables.hpp names): runs always, the others where
/// the study sweeps or holds what they need.
std::vector<std::string> applicableTables(const HtmlReportInput& in);
/// The figures that apply (figures.hpp names).
std::vector<std::string> applicableFigures(const HtmlReportInput& in);
/// The page.
std::string htmlReport(const HtmlReportInput& in);
/// Gather the input of `study_file` and write its page to `out` (default: report.html in the
/// study's work folder); returns the path written.
std::string writeHtmlReport(const std::string& study_file, const ViewOptions& o, const std::string& out);

}  // namespace crater::sweep
