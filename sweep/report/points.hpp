#pragma once
/// @file points.hpp
/// @brief A study's database opened read-only, and its finished points as the reports see
/// them: coordinates, scene and the typed result (io/run_result.hpp), with the series the
/// figures draw. Reports and figures read the database only, never the point folders.
#include <map>
#include <memory>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "database.hpp"
#include "io/run_result.hpp"
#include "status.hpp"
#include "study.hpp"
#include "study_store.hpp"
#include "workdir.hpp"

namespace crater::sweep {

/// What every read-only view takes from the command line.
struct ViewOptions {
  std::string workdir;
  std::vector<std::string> overrides;
  std::string format = "table";
};

/// A study, its work folder and its database, opened for reading.
struct OpenedStudy {
  StudySpec spec;
  std::unique_ptr<Workdir> wd;
  std::unique_ptr<db::Database> db;
  int64_t study = -1;
};
/// Open a study's database read-only; throws SceneError naming the study when it was never run.
OpenedStudy openStudy(const std::string& study_file, const ViewOptions& o);

/// A series of a point (x and value), as ingested.
struct Series {
  std::vector<double> x, value;
};

/// A finished point as the reports see it.
struct PointData {
  std::string id;
  db::PointStatus status = db::PointStatus::Done;
  nlohmann::json coords, scene;
  RunResult result;
  std::map<std::string, Series> series;  ///< the figures' series (loadPoints fills them)
};

/// Finished points of a study (status done), in expansion order.
std::vector<PointData> loadPoints(const std::string& study_file, const ViewOptions& o);

/// The pi groups of a point: result.json's "scaling", or for a result written before the engine
/// recorded them, from its scene (the scene's own "materials" included) and its stored mass.
ScalingResult scalingOf(const PointData& p);
/// The whole projectile's mass of a point [kg]. Results written before the engine recorded
/// projectile.modelled_fraction hold the modelled part's mass (a quarter for "3d/4").
double projectileMass(const PointData& p);

/// "rz", "3d", or "3d/2" and "3d/4" for a half and a quarter through symmetry planes.
std::string geometryOf(const PointData& p);
std::string materialOf(const PointData& p);
/// The projectile's speed [m/s]; NaN without a projectile.
double speedOf(const PointData& p);
/// Legend text of one run: material, speed, geometry and h.
std::string runLabel(const PointData& p);
/// The sand's spacing where the projectile strikes: resolution.contact_h in a contact zone, else h.
double impactSpacing(const PointData& p);
/// Its projectile on the fitted lattice (resolution.projectile_h = "fitted", whole rings across r_p).
bool fittedProjectile(const PointData& p);
/// printf-style text of a number, "" for NaN.
std::string fmt(double v, const char* f = "%.4g");
/// "v ± e".
std::string pm(double v, double e, const char* f = "%.3f");

}  // namespace crater::sweep
