#include <cmath>
#include <cstdio>

#include "scene/scene.hpp"
#include "util/config_reader.hpp"

namespace crater {

namespace {

/// The target block; `depth_given` says whether a cylinder's depth was given (else it follows
/// the radius, also when "radius" is "auto").
void readTarget(ObjectReader& root, Scene& s, bool& depth_given) {
  auto t = root.object("target");
  auto& T = s.target;
  const std::string shape = t.choice("shape", "hemisphere", {"hemisphere", "box", "cylinder"});
  T.shape = shape == "box" ? TargetShape::Box : shape == "cylinder" ? TargetShape::Cylinder : TargetShape::Hemisphere;
  if (T.shape == TargetShape::Box) {
    T.size_x = t.number("size_x", 0.0, 100.0, false, true);
    T.size_y = t.number("size_y", T.size_x, 0.0, 100.0, false, true);
    T.depth = t.number("depth", 0.0, 100.0, false, true);
    T.radius = 0.5 * std::min(T.size_x, T.size_y);
    T.periodic = t.boolean("periodic", false);
  } else {
    if (t.has("radius") && t.raw("radius").is_string()) {
      if (t.raw("radius").get<std::string>() != "auto")
        throw SceneError("target.radius: expected a number in (0, 100] or \"auto\"");
      T.radius_auto = true;
      T.radius = 0.0;
    } else {
      T.radius = t.number("radius", 0.15, 0.0, 100.0, false, true);
    }
    depth_given = T.shape == TargetShape::Cylinder && t.has("depth");
    T.depth = depth_given ? t.number("depth", 0.0, 100.0, false, true) : T.radius;
  }
  T.shell = t.number("shell", 0.005, 0.0, 100.0);
  const std::string walls = t.choice("walls", "shell", {"shell", "floor", "slip_floor"});
  T.walls = walls == "floor" ? WallKind::Floor : walls == "slip_floor" ? WallKind::SlipFloor : WallKind::Shell;
  if (T.walls == WallKind::SlipFloor && T.shape == TargetShape::Hemisphere)
    throw SceneError("target.walls: \"slip_floor\" needs a flat base (\"shape\": \"cylinder\" or \"box\")");
  if (t.has("floor_radius")) {
    if (T.shape != TargetShape::Cylinder || T.walls != WallKind::Floor)
      throw SceneError("target.floor_radius: only a cylinder on a fixed floor (\"shape\": \"cylinder\", \"walls\": "
                       "\"floor\") has one; a slip floor has no edge");
    T.floor_radius = t.number("floor_radius", 0.0, 0.0, 100.0, false, true);
    if (!T.radius_auto && T.floor_radius < T.radius)
      throw SceneError("target.floor_radius: must be at least target.radius (" + std::to_string(T.radius) + " m)");
  }
  T.material = t.string("material", "quartz");
  T.porosity = t.number("porosity", 0.4, 0.0, 1.0, true);
  T.poisson = t.number("poisson", 0.25, -1.0, 0.5, true, true);
  t.finish();
  if (s.geometry == Geometry::RZ && T.shape == TargetShape::Box)
    throw SceneError("target.shape: a box is not axisymmetric; geometry \"rz\" needs \"hemisphere\" or \"cylinder\"");
  if (T.periodic && (s.symmetry_x || s.symmetry_y))
    throw SceneError("target.periodic: cannot be combined with symmetry planes");
}

void readProjectile(ObjectReader& root, Scene& s) {
  if (!root.hasValue("projectile")) {
    s.projectile.present = false;  // "projectile": null or absent: an unstruck target
    return;
  }
  auto p = root.object("projectile");
  auto& P = s.projectile;
  P.shape = p.choice("shape", "cylinder", {"cylinder", "sphere"});
  P.radius = p.number("radius", 0.005, 0.0, 10.0, false, true);
  P.height = P.shape == "cylinder" ? p.number("height", 2.0 * P.radius, 0.0, 10.0, false, true) : 2.0 * P.radius;
  P.material = p.string("material", "polycarbonate");
  P.speed = p.number("speed", 100.0, 0.0, 10000.0);
  P.angle_deg = p.number("angle_deg", 90.0, 0.0, 90.0, false, true);
  p.finish();
  if (s.geometry == Geometry::RZ && P.angle_deg != 90.0)
    throw SceneError("projectile.angle_deg: an oblique impact is not axisymmetric; geometry \"rz\" needs 90 (use \"3d\" "
                     "with symmetry.y for a half domain)");
  // An oblique projectile travels downrange along +x in the plane y = 0 (setup.cpp): the
  // plane of incidence y = 0 is a mirror plane of the scene, the plane x = 0 is not. Mirrored
  // across x = 0 the run would be two projectiles converging on the impact point.
  if (s.symmetry_x && P.angle_deg != 90.0) {
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "symmetry.x: the plane x = 0 is not a mirror plane of an oblique impact (projectile.angle_deg = "
                  "%g, downrange +x); use symmetry.y alone (the plane of incidence y = 0) for a half domain",
                  P.angle_deg);
    throw SceneError(msg);
  }
}

/// "numerics": kernel_correction true, false or "target" (the sand only). Absent, the
/// projectile's part is left to resolveScene.
void readNumerics(ObjectReader& root, Scene& s) {
  if (!root.has("numerics")) return;
  auto n = root.object("numerics");
  if (n.has("kernel_correction") && n.raw("kernel_correction").is_string()) {
    if (n.raw("kernel_correction").get<std::string>() != "target")
      throw SceneError("numerics.kernel_correction: expected true, false or \"target\" (the sand only)");
    s.correct_projectile = false;
    s.correct_projectile_given = true;
  } else if (n.has("kernel_correction")) {
    s.kernel_correction = n.boolean("kernel_correction", true);
    s.correct_projectile = true;  // true means everywhere
    s.correct_projectile_given = true;
  }
  s.individual_steps = n.choice("time_steps", "individual", {"global", "individual"}) == "individual";
  s.tensionless_contact = n.choice("contact", "bonded", {"bonded", "tensionless"}) == "tensionless";
  const std::string continuity = n.choice("continuity", "published", {"published", "mass", "corrected"});
  s.mass_continuity = continuity == "mass";
  s.corrected_continuity = continuity == "corrected";
  s.density_floor = n.number("density_floor", s.defaultDensityFloor(), 0.0, 1.0, true);
  n.finish();
}

void readRun(ObjectReader& root, Scene& s) {
  if (!root.has("run")) return;
  auto r = root.object("run");
  s.run.end_time = r.number("end_time", 0.3, 0.0, 1000.0, false, true);
  if (r.has("settle_time")) {
    if (r.raw("settle_time").is_string()) {
      if (r.raw("settle_time").get<std::string>() != "auto")
        throw SceneError("run.settle_time: expected a number in [0, 10] or \"auto\"");
    } else {
      s.run.settle_time = r.number("settle_time", 0.0, 10.0);
    }
  }
  s.run.cfl = r.number("cfl", 0.5, 0.0, 1.0, false, true);
  s.run.energy_interval = r.number("energy_interval", 0.0, 0.0, 1000.0);
  s.run.snapshots = static_cast<int>(r.integer("snapshots", 0, 0, 100000));
  s.run.auto_end = r.boolean("auto_end", false);
  s.run.allow_small_target = r.boolean("allow_small_target", false);
  s.run.checkpoint_steps = static_cast<int>(r.integer("checkpoint_steps", 1000, 0, 100000000));
  s.run.max_particles = r.integer("max_particles", 0, 0, 1000000000000000L);
  r.finish();
}

void readDiagnostics(ObjectReader& root, Scene& s) {
  if (!root.has("diagnostics")) return;
  auto d = root.object("diagnostics");
  auto lengths = [&](const std::string& key, std::vector<double>& out) {
    if (!d.has(key)) return;
    const auto& a = d.raw(key);
    if (!a.is_array() || a.empty() || a.size() > 50)
      throw SceneError(d.at(key) + ": expected a list of 1 to 50 lengths in [0, 10] m");
    out.clear();
    for (const auto& v : a) {
      if (!v.is_number() || v.get<double>() < 0.0 || v.get<double>() > 10.0)
        throw SceneError(d.at(key) + ": expected a list of 1 to 50 lengths in [0, 10] m");
      out.push_back(v.get<double>());
    }
  };
  lengths("probe_depths", s.diagnostics.probe_depths);
  lengths("probe_distances", s.diagnostics.probe_distances);
  s.diagnostics.probe_interval = d.number("probe_interval", 0.0, 0.0, 1.0);
  s.diagnostics.accelerometer_bandwidth = d.number("accelerometer_bandwidth", 1e4, 1.0, 1e8);
  d.finish();
}

}  // namespace

Scene readScene(const nlohmann::json& j) {
  Scene s;
  s.source = j;
  ObjectReader root(j, "");
  const std::string geometry = root.choice("geometry", "3d", {"3d", "rz", "auto"});
  s.geometry = geometry == "rz" ? Geometry::RZ : Geometry::ThreeD;
  s.geometry_auto = geometry == "auto";
  // A resolved scene (a study point's scene.json) records what "auto" chose, and keeps it.
  if (root.has("geometry_auto")) {
    if (s.geometry_auto) throw SceneError("geometry_auto: the record of an \"auto\" choice; give it with geometry 3d or rz");
    s.geometry_reason = root.string("geometry_auto", "");
  }
  if (root.has("materials")) s.library.merge(root.raw("materials"));
  if (root.has("symmetry")) {
    auto sym = root.object("symmetry");
    s.symmetry_x = sym.boolean("x", false);
    s.symmetry_y = sym.boolean("y", false);
    sym.finish();
    if (s.geometry == Geometry::RZ && (s.symmetry_x || s.symmetry_y))
      throw SceneError("symmetry: mirror planes apply to geometry \"3d\" only (rz is already axisymmetric)");
    if (s.geometry_auto && (s.symmetry_x || s.symmetry_y))
      throw SceneError("symmetry: geometry \"auto\" chooses the mirror planes; give geometry \"3d\" to set them");
  }
  readTarget(root, s, s.target.depth_given);
  readProjectile(root, s);
  {
    auto r = root.object("resolution");
    s.h = r.number("h", 0.0, 10.0, false, true);
    s.support = r.number("support", 2.0, 1.0, 5.0);
    s.jitter = r.number("jitter", 0.0, 0.0, 0.25);
    s.seed = r.integer("seed", 0, 0, 2147483647);
    s.graded_radius = r.number("graded_radius", 0.0, 0.0, 100.0);
    s.h_far = r.number("h_far", 4.0 * s.h, s.h, 100.0 * s.h);  // used only with graded_radius
    s.grading_ratio = r.number("grading_ratio", 1.1, 1.0, 1.5);
    // The contact zone (docs/model.md 1c): contact_h from h / 16 to below h, within
    // contact_radius (default 2 r_p) of the impact point.
    s.contact_h = r.number("contact_h", 0.0, 0.0, s.h);
    if (s.contactZone() && !(s.contact_h >= s.h / 16.0 && s.contact_h < s.h))
      throw SceneError("resolution.contact_h: must lie in [h/16, h) (m), or be 0 for no contact zone");
    const double r_p0 = s.projectile.present ? s.projectile.radius : 0.0;
    s.contact_radius = r.number("contact_radius", 2.0 * r_p0, 0.0, 100.0);
    const double hi = s.impactSpacing();  // the sand's spacing where the projectile strikes
    if (r.has("projectile_h") && r.raw("projectile_h").is_string()) {
      if (r.raw("projectile_h").get<std::string>() != "fitted")
        throw SceneError("resolution.projectile_h: expected a spacing in [h/2, h] (m) or \"fitted\" (h: contact_h where given)");
      // "fitted": the largest spacing <= h that puts a whole number of rings across r_p, so the
      // projectile's lattice edge is r_p at every h (on the sand's h it is 1.03 / 1.16 / 1.03 r_p
      // at h = 0.258 / 0.194 / 0.129 cm: docs/model.md 1c). No projectile, or r_p a multiple of h: h.
      s.projectile_h = r_p0 >= 0.5 * hi ? Scene::fittedProjectileSpacing(r_p0, hi) : hi;
    } else {
      s.projectile_h = r.number("projectile_h", hi, 0.5 * hi, hi);
    }
    if (s.graded() && !(s.grading_ratio > 1.0))
      throw SceneError("resolution.grading_ratio: must lie in (1, 1.5] for a graded target");
    r.finish();
  }
  s.gravity = root.number("gravity", 9.8, 0.0, 1000.0);
  if (root.has("viscosity")) {
    auto v = root.object("viscosity");
    s.alpha = v.number("alpha", 1.0, 0.0, 10.0);
    s.beta = v.number("beta", 2.0, 0.0, 10.0);
    const std::string scheme =
        v.choice("scheme", "published", {"published", "morris_monaghan", "morris_monaghan_balsara"});
    s.viscosity_switch = scheme != "published";
    s.balsara_limiter = scheme == "morris_monaghan_balsara";
    s.alpha_min = v.number("alpha_min", 0.1, 0.0, 10.0);
    s.switch_decay = v.number("decay", 0.2, 0.01, 1.0);
    if (s.alpha_min > s.alpha)
      throw SceneError("viscosity.alpha_min: must lie in [0, viscosity.alpha = " + std::to_string(s.alpha) + "]");
    v.finish();
  }
  s.density_floor = s.defaultDensityFloor();  // numerics may give its own
  readNumerics(root, s);
  readRun(root, s);
  readDiagnostics(root, s);
  root.finish();
  return s;
}

}  // namespace crater
