#pragma once
/// @file report_tables.hpp
/// @brief The tables of `sweep report` (what a paper would print, docs/model.md 6 and 7), in one registry that also feeds the CLI's allowed values and help.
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

}  // namespace crater::sweep
