#include "report/points.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "materials/material_library.hpp"
#include "pi_scaling.hpp"
#include "scene/scene.hpp"
#include "util/config_reader.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

OpenedStudy openStudy(const std::string& file, const ViewOptions& o) {
  OpenedStudy s;
  s.spec = loadStudy(file, o.overrides);
  s.wd = std::make_unique<Workdir>(o.workdir, file, s.spec.name);
  if (!fs::exists(s.wd->database()))
    throw SceneError(file + ": study " + s.spec.name + " has not been run (no " + s.wd->database() + ")");
  s.db = std::make_unique<db::Database>(s.wd->database(), db::Database::Mode::ReadOnly);
  db::StudyStore store(*s.db);
  s.study = store.findStudy(s.spec.name, s.spec.variant());
  if (s.study < 0)
    throw SceneError(file + ": study " + s.spec.name +
                     (s.spec.variant().empty() ? "" : " with --set " + s.spec.variant()) + " has not been run in " +
                     s.wd->root());
  return s;
}

namespace {

/// The series the figures draw (ingest.cpp stores them).
const char* const kFigureSeries[] = {"profile.z_surface_m", "profile.z_initial_m", "attenuation.P_over_P0"};

}  // namespace

std::vector<PointData> loadPoints(const std::string& study_file, const ViewOptions& o) {
  OpenedStudy s = openStudy(study_file, o);
  db::StudyStore store(*s.db);
  auto q = s.db->prepare("SELECT result_json FROM results WHERE point_id = ?1");
  std::vector<PointData> out;
  for (const auto& p : store.points(s.study)) {
    if (p.status != db::PointStatus::Done) continue;
    q.bind(1, p.id);
    if (!q.step()) {
      q.reset();
      continue;
    }
    PointData d;
    d.id = p.id;
    d.status = p.status;
    d.coords = json::parse(p.coords_json);
    d.scene = json::parse(p.scene_json);
    d.result = RunResult::fromJson(json::parse(q.text(0)));
    q.reset();
    for (const char* name : kFigureSeries) {
      const db::SeriesData sd = store.series(p.id, name);
      if (!sd.x.empty()) d.series[name] = {sd.x, sd.value};
    }
    out.push_back(std::move(d));
  }
  return out;
}

double projectileMass(const PointData& p) {
  const double m = p.result.projectile.mass_kg;
  if (p.result.projectile.modelled_fraction > 0.0) return m;
  // Old results: the quarter's mass inflated pi_R by 4^(1/3) for every "3d/4" run.
  const std::string g = geometryOf(p);
  return g == "3d/4" ? 4.0 * m : g == "3d/2" ? 2.0 * m : m;
}

ScalingResult scalingOf(const PointData& p) {
  if (p.result.scaling.known) return p.result.scaling;
  // A result from before the engine recorded its pi groups: the densities from the scene's
  // library (the built-in one with the scene's own "materials" merged), as the engine did.
  ScalingResult s;
  const json& sc = p.scene;
  if (!sc.contains("projectile") || sc["projectile"].is_null()) return s;
  MaterialLibrary lib = MaterialLibrary::builtin();
  if (sc.contains("materials")) lib.merge(sc["materials"]);
  const Material t = lib.resolve(sc["target"]["material"].get<std::string>(), sc["target"]["porosity"].get<double>(),
                                 sc["target"]["poisson"].get<double>(), "target.material");
  const Material pr = lib.resolve(sc["projectile"]["material"].get<std::string>(), "projectile.material");
  s.known = true;
  s.material = t.name;
  s.target_density = t.referenceDensity();
  s.projectile_density = pr.referenceDensity();
  if (t.crater_scaling.known) s.experiment_a = t.crater_scaling.a;
  const auto g = [&](double R) {
    return analysis::piGroups(R, s.target_density, projectileMass(p), sc["gravity"].get<double>(),
                              sc["projectile"]["radius"].get<double>(), sc["projectile"]["speed"].get<double>(),
                              s.projectile_density);
  };
  const CraterMetrics& c = p.result.crater;
  s.pi_2 = g(c.rim_radius).pi_2;
  s.pi_4 = g(c.rim_radius).pi_4;
  if (c.found) s.pi_R = g(c.rim_radius).pi_R;
  if (c.apparent_found) s.pi_R_apparent = g(c.apparent_radius).pi_R;
  return s;
}

std::string geometryOf(const PointData& p) {
  const auto& sc = p.scene;
  if (sc.value("geometry", "3d") == "rz") return "rz";
  int planes = 0;
  if (sc.contains("symmetry"))
    for (const char* k : {"x", "y"}) planes += sc["symmetry"].value(k, false) ? 1 : 0;
  return planes == 0 ? "3d" : planes == 1 ? "3d/2" : "3d/4";
}

std::string materialOf(const PointData& p) { return p.scene["target"]["material"].get<std::string>(); }

double speedOf(const PointData& p) {
  return p.scene["projectile"].is_null() ? NAN : p.scene["projectile"]["speed"].get<double>();
}

std::string runLabel(const PointData& p) {
  // A released column has no projectile ("projectile": null): it is named by its sand alone.
  const json& proj = p.scene.contains("projectile") ? p.scene["projectile"] : json();
  const std::string what = proj.is_object() ? " " + fmt(proj.value("speed", NAN)) + " m/s" : " column";
  std::string label =
      materialOf(p) + what + ", " + geometryOf(p) + ", h " + fmt(100 * p.scene["resolution"]["h"].get<double>()) + " cm";
  // The numerical schemes beyond the paper's, where chosen: two points of one h apart by scheme
  // (a convergence study's blocks) would otherwise read alike.
  const json& sc = p.scene;
  if (sc.contains("viscosity") && sc["viscosity"].value("scheme", "published") != "published")
    label += ", " + sc["viscosity"]["scheme"].get<std::string>();
  if (sc.contains("numerics")) {
    if (sc["numerics"].value("continuity", "published") == "mass") label += ", mass continuity";
    if (sc["numerics"].value("continuity", "published") == "corrected") label += ", corrected continuity";
    if (sc["numerics"].value("contact", "bonded") == "tensionless") label += ", tensionless";
  }
  // The contact zone (resolution.contact_h, docs/model.md 1c): the sand's spacing where the
  // projectile strikes, and the projectile's unless it has its own.
  const json& res = sc["resolution"];
  if (res.contains("contact_h"))
    label += ", contact zone " + fmt(100 * res["contact_h"].get<double>()) + " cm within " +
             fmt(100 * res.value("contact_radius", 0.0)) + " cm";
  // The projectile on a lattice of its own (resolution.projectile_h): "fitted" where it is
  // r_p / ceil(r_p / h), whole rings across r_p (docs/model.md 1c).
  if (res.contains("projectile_h") && proj.is_object() && proj.contains("radius") &&
      res["projectile_h"].get<double>() != impactSpacing(p))
    label += fittedProjectile(p) ? ", fitted projectile"
                                 : ", projectile h " + fmt(100 * res["projectile_h"].get<double>()) + " cm";
  return label;
}

double impactSpacing(const PointData& p) {
  const json& r = p.scene["resolution"];
  return r.contains("contact_h") ? r["contact_h"].get<double>() : r["h"].get<double>();
}

bool fittedProjectile(const PointData& p) {
  const json& r = p.scene["resolution"];
  const json& proj = p.scene.contains("projectile") ? p.scene["projectile"] : json();
  if (!r.contains("projectile_h") || !proj.is_object() || !proj.contains("radius")) return false;
  const double h = impactSpacing(p);  // the sand's spacing at the impact point, as the engine fits it
  return std::abs(r["projectile_h"].get<double>() - crater::Scene::fittedProjectileSpacing(proj["radius"].get<double>(), h)) <=
         1e-9 * h;
}

std::string fmt(double v, const char* f) {
  if (!std::isfinite(v)) return "";
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string pm(double v, double e, const char* f) {
  if (!std::isfinite(v)) return "";
  return fmt(v, f) + " ± " + fmt(e, f);
}

}  // namespace crater::sweep
