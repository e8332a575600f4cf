#pragma once
/// @file figures.hpp
/// @brief The figures of `sweep plot` and `sweep report --figures`: the numbers behind each as
/// JSON (from the database only) in one registry that also feeds the CLI's allowed values and
/// help; analysis/plot_study.py draws them with matplotlib.
#include <map>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "report/points.hpp"

namespace crater::sweep {

struct FigureKind {
  const char* name;
  const char* help;
  nlohmann::json (*data)(const std::vector<PointData>& pts, const std::string& axis);
};
const std::vector<FigureKind>& figures();
std::vector<std::string> figureNames();
/// The numbers behind figure `name`; throws SceneError for an unknown name.
nlohmann::json figureData(const std::string& name, const std::vector<PointData>& pts, const std::string& axis = "");
/// Draw `data` into `out` as `format` (png or svg) with analysis/plot_study.py; returns its
/// exit status.
int drawFigure(const nlohmann::json& data, const std::string& out, const std::string& format = "png");

/// The pi groups of a study's cratered points, per target material (scaling table and figure).
struct MaterialSeries {
  std::vector<double> pi2, piR, pi4, v, core, cs0;
  std::vector<double> piR_app;  ///< pi_R of the apparent radius; NaN where absent
  /// The run's seismic decay, peak |a_z| 0.5 cm deep = C (distance / R_rim)^k: k and C (the
  /// peak at the rim) [m/s^2]; NaN where not fitted.
  std::vector<double> seismic_k, seismic_rim;
  std::vector<bool> target_ok;  ///< target radius >= 1.5 R_rim: the wall did not shrink it
  double experiment_a = NAN;    ///< the material's laboratory exponent (from the results)
};
std::map<std::string, MaterialSeries> piSeries(const std::vector<PointData>& pts);

}  // namespace crater::sweep
