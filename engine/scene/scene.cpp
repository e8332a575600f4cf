#include "scene/scene.hpp"

#include <cmath>
#include <cstdio>


namespace crater {

namespace {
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

nlohmann::json Scene::resolved() const {
  nlohmann::json j;
  j["geometry"] = geometry == Geometry::RZ ? "rz" : "3d";
  j["symmetry"] = {{"x", symmetry_x}, {"y", symmetry_y}};
  if (!geometry_reason.empty()) j["geometry_auto"] = geometry_reason;  // what "auto" chose and why
  nlohmann::json t = {{"shape", shapeName(target.shape)}, {"shell", target.shell},
                      {"walls", target.walls == WallKind::Floor       ? "floor"
                                 : target.walls == WallKind::SlipFloor ? "slip_floor"
                                                                       : "shell"},
                      {"material", target.material}, {"porosity", target.porosity}, {"poisson", target.poisson}};
  if (target.shape == TargetShape::Box) {
    t["size_x"] = target.size_x; t["size_y"] = target.size_y; t["depth"] = target.depth;
    t["periodic"] = target.periodic;
  } else {
    t["radius"] = target.radius;  // "auto" resolved to its value
    if (target.shape == TargetShape::Cylinder) t["depth"] = target.depth;
    if (target.floor_radius > 0.0) t["floor_radius"] = target.floor_radius;  // only where given: ids stay
  }
  j["target"] = t;
  if (projectile.present)
    j["projectile"] = {{"shape", projectile.shape}, {"radius", projectile.radius}, {"height", projectile.height},
                       {"material", projectile.material}, {"speed", projectile.speed},
                       {"angle_deg", projectile.angle_deg}};
  else
    j["projectile"] = nullptr;
  j["resolution"] = {{"h", h}, {"support", support}};
  if (graded()) {  // only where given, as the jitter
    j["resolution"]["graded_radius"] = graded_radius;
    j["resolution"]["h_far"] = h_far;
    j["resolution"]["grading_ratio"] = grading_ratio;
  }
  if (contactZone()) {  // only where given: the ids of scenes without one stay
    j["resolution"]["contact_h"] = contact_h;
    j["resolution"]["contact_radius"] = contact_radius;
  }
  if (projectileSpacing() != h) j["resolution"]["projectile_h"] = projectile_h;  // only where finer
  if (jitter > 0.0) {  // only where given: the ids of unjittered scenes stay
    j["resolution"]["jitter"] = jitter;
    j["resolution"]["seed"] = seed;
  }
  j["gravity"] = gravity;
  j["viscosity"] = {{"alpha", alpha}, {"beta", beta}};
  if (viscosity_switch) {  // only where chosen: the published scenes keep their ids
    j["viscosity"]["scheme"] = balsara_limiter ? "morris_monaghan_balsara" : "morris_monaghan";
    j["viscosity"]["alpha_min"] = alpha_min;
    j["viscosity"]["decay"] = switch_decay;
  }
  // "target" only where it was chosen, so that every other scene keeps its canonical text (and
  // its study point id).
  j["numerics"] = {{"kernel_correction", kernel_correction && !correct_projectile ? nlohmann::json("target")
                                                                                 : nlohmann::json(kernel_correction)}};
  j["numerics"]["time_steps"] = individual_steps ? "individual" : "global";
  if (tensionless_contact) j["numerics"]["contact"] = "tensionless";  // only where chosen: ids stay
  if (mass_continuity) j["numerics"]["continuity"] = "mass";
  if (corrected_continuity) j["numerics"]["continuity"] = "corrected";
  // Where it is not the scheme's default, and always with a contact zone (whose default it
  // became after that zone's first runs): the ids of every other scene stay.
  if (density_floor != defaultDensityFloor() || contactZone()) j["numerics"]["density_floor"] = density_floor;
  nlohmann::json r = {{"end_time", run.end_time}, {"cfl", run.cfl}, {"energy_interval", run.energy_interval},
                      {"snapshots", run.snapshots}, {"auto_end", run.auto_end},
                      {"allow_small_target", run.allow_small_target},
                      {"checkpoint_steps", run.checkpoint_steps}};
  if (run.settle_time < 0) r["settle_time"] = "auto"; else r["settle_time"] = run.settle_time;
  if (run.max_particles > 0) r["max_particles"] = run.max_particles;  // only when given: ids stay
  j["run"] = r;
  j["diagnostics"] = {{"probe_depths", diagnostics.probe_depths}, {"probe_distances", diagnostics.probe_distances},
                      {"probe_interval", diagnostics.probe_interval}};
  if (diagnostics.accelerometer_bandwidth != 1e4)  // only where given: ids stay
    j["diagnostics"]["accelerometer_bandwidth"] = diagnostics.accelerometer_bandwidth;
  if (source.contains("materials")) j["materials"] = source["materials"];
  return j;
}

}  // namespace crater
