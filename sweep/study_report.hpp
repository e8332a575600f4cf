#pragma once
/// @file study_report.hpp
/// @brief `sweep report` and `sweep plot`: the tables and figures a paper would print, from a
/// study's database (MODEL.md sections 6 and 7).
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "report_tables.hpp"

namespace crater::sweep {

/// A finished point as the reports see it.
struct PointData {
  std::string id, status;
  nlohmann::json coords, scene, result;
  std::string dir;
  double metric(const std::string& name, double fallback = NAN) const;
  /// A result.json entry by dotted path ("diagnostics.peak_pressure"); null when absent.
  const nlohmann::json& node(const std::string& name) const;
};

/// Finished points of a study (status done), in expansion order.
std::vector<PointData> loadPoints(const std::string& study_file, const ViewOptions& o);

/// runs | scaling | convergence | porosity-poisson | ensemble (replicates pooled: mean, sd, se)
Table reportTable(const std::string& table, const std::vector<PointData>& pts, const std::string& axis = "");
/// The numbers behind a figure (scaling, attenuation, seismic, sound-speed, profile, tradeoff),
/// as JSON for the plotting script.
nlohmann::json figureData(const std::string& figure, const std::vector<PointData>& pts, const std::string& axis = "");

int runReport(const std::string& study_file, const std::string& table, const ViewOptions& o,
              const std::string& figures_dir, const std::string& axis);
int runPlot(const std::string& study_file, const std::string& figure, const std::string& out, const ViewOptions& o,
            const std::string& axis);

/// The whole projectile's mass of a point [kg]. Results written before the engine recorded
/// projectile.modelled_fraction hold the modelled part's mass (a quarter for "3d/4").
double projectileMass(const PointData& p);

/// The experimental pi-scaling exponent a of MODEL.md 7 for a material (NaN when unknown).
double experimentalA(const std::string& material);

}  // namespace crater::sweep
