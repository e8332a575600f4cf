#include "scene/scene.hpp"

#include <cmath>
#include <cstdio>

#include "util/config_reader.hpp"
#include "scene/crater_prediction.hpp"

namespace crater {

namespace {
const double kInf = std::numeric_limits<double>::infinity();

std::string shapeName(TargetShape s) {
  switch (s) {
    case TargetShape::Hemisphere: return "hemisphere";
    case TargetShape::Box: return "box";
    default: return "cylinder";
  }
}
}  // namespace

Material Scene::targetMaterial() const {
  return library.resolve(target.material, target.porosity, target.poisson, "target.material");
}
Material Scene::projectileMaterial() const { return library.resolve(projectile.material, "projectile.material"); }

double ProjectileSpec::volume() const {
  return shape == "sphere" ? 4.0 / 3.0 * M_PI * radius * radius * radius : M_PI * radius * radius * height;
}

double Scene::modelledFraction() const {
  if (geometry == Geometry::RZ) return 1.0;
  return (symmetry_x ? 0.5 : 1.0) * (symmetry_y ? 0.5 : 1.0);
}

Scene parseScene(const nlohmann::json& j) {
  Scene s;
  s.source = j;
  ObjectReader root(j, "");
  s.geometry = root.choice("geometry", "3d", {"3d", "rz"}) == "rz" ? Geometry::RZ : Geometry::ThreeD;
  if (root.has("materials")) s.library.merge(root.raw("materials"));

  if (root.has("symmetry")) {
    auto sym = root.object("symmetry");
    s.symmetry_x = sym.boolean("x", false);
    s.symmetry_y = sym.boolean("y", false);
    sym.finish();
    if (s.geometry == Geometry::RZ && (s.symmetry_x || s.symmetry_y))
      throw SceneError("symmetry: mirror planes apply to geometry \"3d\" only (rz is already axisymmetric)");
  }

  bool depth_given = false;
  {  // target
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
      // A cylinder's depth defaults to its radius (set below for "radius": "auto").
      T.depth = T.shape == TargetShape::Cylinder && t.has("depth") ? t.number("depth", 0.0, 100.0, false, true)
                                                                   : T.radius;
      depth_given = T.shape == TargetShape::Cylinder && t.has("depth");
    }
    T.shell = t.number("shell", 0.005, 0.0, 100.0);
    T.walls = t.choice("walls", "shell", {"shell", "floor"}) == "floor" ? WallKind::Floor : WallKind::Shell;
    T.material = t.string("material", "quartz");
    T.porosity = t.number("porosity", 0.4, 0.0, 1.0, true);
    T.poisson = t.number("poisson", 0.25, -1.0, 0.5, true, true);
    t.finish();
    if (s.geometry == Geometry::RZ && T.shape == TargetShape::Box)
      throw SceneError("target.shape: a box is not axisymmetric; geometry \"rz\" needs \"hemisphere\" or \"cylinder\"");
    if (T.periodic && (s.symmetry_x || s.symmetry_y))
      throw SceneError("target.periodic: cannot be combined with symmetry planes");
  }

  if (root.has("projectile")) {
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
      throw SceneError("projectile.angle_deg: an oblique impact is not axisymmetric; geometry \"rz\" needs 90 (use \"3d\" with symmetry.y for a half domain)");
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
  } else {
    root.has("projectile");
    s.projectile.present = false;  // "projectile": null or absent: an unstruck target
  }

  {
    auto r = root.object("resolution");
    s.h = r.number("h", 0.0, 10.0, false, true);
    s.support = r.number("support", 2.0, 1.0, 5.0);
    r.finish();
  }
  s.gravity = root.number("gravity", 9.8, 0.0, 1000.0);

  if (root.has("viscosity")) {
    auto v = root.object("viscosity");
    s.alpha = v.number("alpha", 1.0, 0.0, 10.0);
    s.beta = v.number("beta", 2.0, 0.0, 10.0);
    v.finish();
  }
  // An oblique projectile's stress rate takes the plain gradient unless the scene says otherwise:
  // with the corrected one, the sheared projectile gains energy from nowhere (measured at h =
  // r_p and h = r_p / 2; docs/validation.md, oblique impact). Vertical impacts keep MODEL.md 1's
  // default; none of theirs has shown it.
  s.correct_projectile = !(s.projectile.present && s.projectile.angle_deg != 90.0);
  if (root.has("numerics")) {
    auto n = root.object("numerics");
    if (n.has("kernel_correction") && n.raw("kernel_correction").is_string()) {
      if (n.raw("kernel_correction").get<std::string>() != "target")
        throw SceneError("numerics.kernel_correction: expected true, false or \"target\" (the sand only)");
      s.correct_projectile = false;
    } else if (n.has("kernel_correction")) {
      s.kernel_correction = n.boolean("kernel_correction", true);
      s.correct_projectile = true;  // true means everywhere
    }
    n.finish();
  }
  if (root.has("run")) {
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
    r.finish();
  }
  if (root.has("diagnostics")) {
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
    d.finish();
  }
  root.finish();

  // Cross-field checks. First the materials, then the target size against the predicted
  // crater (MODEL.md 8).
  if (s.targetMaterial().kind != MaterialKind::Granular)
    throw SceneError("target.material = \"" + s.target.material + "\" is not a granular material");
  if (s.projectile.present) s.projectileMaterial();
  const CraterPrediction crater = predictCrater(s);
  if (s.target.radius_auto) {
    if (!crater.known) throw SceneError("target.radius = \"auto\": no crater prediction (" + crater.why_unknown + ")");
    s.target.radius = autoTargetRadius(crater);
    if (!depth_given) s.target.depth = s.target.radius;
  } else if (crater.known && !s.run.allow_small_target && s.target.radius < kTargetOverCrater * crater.radius) {
    char msg[512];
    std::snprintf(msg, sizeof msg,
                  "target.radius = %.4g m is below 1.5 x the predicted crater radius %.3g m (MODEL.md 8): give at "
                  "least %.3g m or \"auto\", or set run.allow_small_target (crater run --allow-small-target) to "
                  "accept a crater shrunk by the wall",
                  s.target.radius, crater.radius, autoTargetRadius(crater));
    throw SceneError(msg);
  }
  const auto& T = s.target;
  if (T.shell >= T.radius) throw SceneError("target.shell: must be smaller than the target radius");
  const double extent = T.shape == TargetShape::Box ? std::min({T.size_x, T.size_y, T.depth}) : std::min(T.radius, T.depth);
  if (extent < 4.0 * s.h)
    throw SceneError("resolution.h = " + std::to_string(s.h) + " is too coarse for the target (need h <= " +
                     std::to_string(extent / 4.0) + ", a quarter of its smallest extent)");
  if (s.projectile.present && s.projectile.radius < 0.5 * s.h)
    throw SceneError("projectile.radius = " + std::to_string(s.projectile.radius) +
                     " is below half the smoothing length h; no particle would represent it");
  return s;
}

nlohmann::json Scene::resolved() const {
  nlohmann::json j;
  j["geometry"] = geometry == Geometry::RZ ? "rz" : "3d";
  j["symmetry"] = {{"x", symmetry_x}, {"y", symmetry_y}};
  nlohmann::json t = {{"shape", shapeName(target.shape)}, {"shell", target.shell},
                      {"walls", target.walls == WallKind::Floor ? "floor" : "shell"},
                      {"material", target.material}, {"porosity", target.porosity}, {"poisson", target.poisson}};
  if (target.shape == TargetShape::Box) {
    t["size_x"] = target.size_x; t["size_y"] = target.size_y; t["depth"] = target.depth;
    t["periodic"] = target.periodic;
  } else {
    t["radius"] = target.radius;  // "auto" resolved to its value
    if (target.shape == TargetShape::Cylinder) t["depth"] = target.depth;
  }
  j["target"] = t;
  if (projectile.present)
    j["projectile"] = {{"shape", projectile.shape}, {"radius", projectile.radius}, {"height", projectile.height},
                       {"material", projectile.material}, {"speed", projectile.speed},
                       {"angle_deg", projectile.angle_deg}};
  else
    j["projectile"] = nullptr;
  j["resolution"] = {{"h", h}, {"support", support}};
  j["gravity"] = gravity;
  j["viscosity"] = {{"alpha", alpha}, {"beta", beta}};
  // "target" only where it was chosen, so that every other scene keeps its canonical text (and
  // its study point id).
  j["numerics"] = {{"kernel_correction", kernel_correction && !correct_projectile ? nlohmann::json("target")
                                                                                 : nlohmann::json(kernel_correction)}};
  nlohmann::json r = {{"end_time", run.end_time}, {"cfl", run.cfl}, {"energy_interval", run.energy_interval},
                      {"snapshots", run.snapshots}, {"auto_end", run.auto_end},
                      {"allow_small_target", run.allow_small_target},
                      {"checkpoint_steps", run.checkpoint_steps}};
  if (run.settle_time < 0) r["settle_time"] = "auto"; else r["settle_time"] = run.settle_time;
  j["run"] = r;
  j["diagnostics"] = {{"probe_depths", diagnostics.probe_depths}, {"probe_distances", diagnostics.probe_distances},
                      {"probe_interval", diagnostics.probe_interval}};
  if (source.contains("materials")) j["materials"] = source["materials"];
  return j;
}

Scene loadScene(const std::string& file, const std::vector<std::string>& overrides) {
  nlohmann::json j = parseJsonFile(file);
  for (const auto& o : overrides) applyOverride(j, o);
  return parseScene(j);
}

}  // namespace crater
