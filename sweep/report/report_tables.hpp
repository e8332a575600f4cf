#pragma once
/// @file report_tables.hpp
/// @brief The tables of `sweep report` (what a paper would print, docs/model.md 6 and 7), in one registry that also feeds the CLI's allowed values and help.
#include <cmath>
#include <string>
#include <vector>

#include "report/points.hpp"
#include "report/table.hpp"

namespace crater::sweep {

struct ReportTableKind {
  const char* name;
  const char* help;
  /// `axis`: the swept field of a convergence table ("" : resolution.h or target.radius).
  Table (*make)(const std::vector<PointData>& pts, const std::string& axis);
};
const std::vector<ReportTableKind>& reportTables();
std::vector<std::string> reportTableNames();
/// The table `name` of the points; throws SceneError for an unknown name.
Table reportTable(const std::string& name, const std::vector<PointData>& pts, const std::string& axis = "");

// The tables, one function each (report_tables.cpp, scaling_table.cpp, convergence_table.cpp).
Table runsTable(const std::vector<PointData>& pts, const std::string& axis);
Table scalingTable(const std::vector<PointData>& pts, const std::string& axis);
Table convergenceTable(const std::vector<PointData>& pts, const std::string& axis);
Table porosityPoissonTable(const std::vector<PointData>& pts, const std::string& axis);
Table collapseTable(const std::vector<PointData>& pts, const std::string& axis);
Table ensembleTable(const std::vector<PointData>& pts, const std::string& axis);
Table publishedTable(const std::vector<PointData>& pts, const std::string& axis);  // published_table.cpp
Table extrapolationTable(const std::vector<PointData>& pts, const std::string& axis);  // extrapolation_table.cpp

/// Richardson extrapolation of one measure from three resolutions h1 < h2 < h3 (means f, their
/// standard errors se; extrapolation_table.cpp): the observed order, the value at h -> 0 and the
/// finest level's grid convergence index (a fraction). NaN with a status saying why where the
/// steps change sign or are not resolved at 2 sigma.
struct RichardsonEstimate {
  double order = NAN, extrapolated = NAN, gci_fine = NAN;
  std::string status;
};
RichardsonEstimate richardson(double h1, double f1, double se1, double h2, double f2, double se2, double h3, double f3,
                              double se3);

}  // namespace crater::sweep
