#include <cmath>
#include <cstdio>
#include <string>

#include "scene/crater_prediction.hpp"
#include "scene/graded_lattice.hpp"
#include "scene/particle_count.hpp"
#include "scene/scene.hpp"
#include "util/config_reader.hpp"

namespace crater {

namespace {

/// geometry "auto": the cheapest model that gives the scene's result. rz for a vertical impact
/// on a round target whose projectile is at least two lattice rings across its radius (r_p / h
/// >= 1.5; measured: rz within 2.2 +- 0.7% of the 3d quarter's rim at r_p / h = 2, 7.7 +- 3.4%
/// below it at r_p / h = 1, docs/validation.md); else the 3d quarter through x = 0 and y = 0
/// for a vertical impact, the half through the plane of incidence y = 0 for an oblique one (the
/// full target's result to round-off); a periodic box has no mirror plane.
void chooseGeometry(Scene& s) {
  const bool vertical = !s.projectile.present || s.projectile.angle_deg == 90.0;
  const bool round = s.target.shape != TargetShape::Box;
  const long rings = s.projectile.present ? long(std::floor(s.projectile.radius / s.h + 0.5)) : 2;
  char why[256];
  if (vertical && round && rings >= 2) {
    s.geometry = Geometry::RZ;
    std::snprintf(why, sizeof why, "rz: a vertical impact on a round target, the projectile %ld lattice rings across "
                  "its radius (r_p / h = %.3g >= 1.5)", rings, s.projectile.present ? s.projectile.radius / s.h : 0.0);
  } else if (s.target.periodic) {
    std::snprintf(why, sizeof why, "3d full: a periodic box has no mirror plane");
  } else if (vertical) {
    s.symmetry_x = s.symmetry_y = true;
    std::snprintf(why, sizeof why, "3d quarter (x = 0, y = 0): a vertical impact%s",
                  round ? " whose projectile is under two lattice rings across its radius (rz needs r_p / h >= 1.5)"
                        : " on a box");
  } else {
    s.symmetry_y = true;
    std::snprintf(why, sizeof why, "3d half (y = 0): an oblique impact, the plane of incidence its mirror plane");
  }
  s.geometry_reason = why;
}

}  // namespace

void resolveScene(Scene& s) {
  if (s.geometry_auto) chooseGeometry(s);
  if (s.targetMaterial().kind != MaterialKind::Granular)
    throw SceneError("target.material = \"" + s.target.material + "\" is not a granular material");
  if (s.projectile.present && s.projectileMaterial().kind != MaterialKind::Elastic)
    throw SceneError("projectile.material = \"" + s.projectile.material +
                     "\" is a granular material; the projectile must be an elastic solid (a library entry of kind "
                     "\"elastic\", e.g. polycarbonate)");
  // A projectile free to move sideways takes the plain gradient in its stress rate unless the
  // scene says otherwise: with the corrected one it gains energy from nowhere. Oblique: the
  // sheared projectile (measured at h = r_p and h = r_p / 2; docs/validation.md, oblique
  // impact). Vertical, in 3d: its sideways motion grows from round-off by e every 0.3-0.7 ms
  // until, by 10 ms, it has more kinetic energy than the impact brought (the full hemisphere at
  // h = 0.387 cm; docs/validation.md, the 3d swirl). A 3d quarter holds it on the axis, but it
  // takes the same default as the full target, so that the two stay the same scene. r-z keeps
  // the model's default (docs/model.md 1): its axis holds the projectile.
  if (!s.correct_projectile_given)
    s.correct_projectile =
        !(s.projectile.present && (s.projectile.angle_deg != 90.0 || s.geometry != Geometry::RZ));
  if (s.target.radius_auto) {
    const CraterPrediction crater = predictCrater(s);
    if (!crater.known) throw SceneError("target.radius = \"auto\": no crater prediction (" + crater.why_unknown + ")");
    s.target.radius = autoTargetRadius(crater);
    if (!s.target.depth_given) s.target.depth = s.target.radius;
  }
}

std::string smallTargetProblem(const Scene& s) {
  if (s.target.radius_auto) return "";
  const CraterPrediction crater = predictCrater(s);
  if (!crater.known || s.target.radius >= kTargetOverCrater * crater.radius) return "";
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "target.radius = %.4g m is below 1.5 x the predicted crater radius %.3g m (docs/model.md 8): give at "
                "least %.3g m or \"auto\", or set run.allow_small_target (crater run --allow-small-target) to "
                "accept a crater shrunk by the wall",
                s.target.radius, crater.radius, autoTargetRadius(crater));
  return msg;
}

namespace {
/// A graded target's fine lattice reaches at least this many predicted crater radii.
constexpr double kGradedOverCrater = 2.0;
}  // namespace

void checkScene(const Scene& s) {
  if (!s.run.allow_small_target) {
    const std::string small = smallTargetProblem(s);
    if (!small.empty()) throw SceneError(small);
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
  if (s.graded() && s.target.shape != TargetShape::Hemisphere)
    throw SceneError("resolution.graded_radius: a graded target is a hemisphere (its shells are the container's); "
                     "give target.shape \"hemisphere\" or graded_radius 0");
  if (s.contactZone()) {
    if (!s.graded() || s.geometry != Geometry::RZ)
      throw SceneError("resolution.contact_h: a contact zone is part of a graded rz target (give geometry \"rz\" and "
                       "resolution.graded_radius)");
    const double r_p = s.projectile.present ? s.projectile.radius : 0.0;
    if (!(s.contact_radius >= std::max(r_p, 4.0 * s.contact_h)))
      throw SceneError("resolution.contact_radius = " + std::to_string(s.contact_radius) +
                       " m: must be at least projectile.radius and 4 contact_h (" +
                       std::to_string(std::max(r_p, 4.0 * s.contact_h)) + " m)");
    if (contactZoneOuterRadius(s) > s.graded_radius - 2.0 * s.h)
      throw SceneError("resolution.contact_radius = " + std::to_string(s.contact_radius) +
                       " m: the contact zone and its shells up to h end at " + std::to_string(contactZoneOuterRadius(s)) +
                       " m, beyond resolution.graded_radius - 2 h; give a smaller contact_radius or a larger graded_radius");
  }
  if (s.projectileSpacing() != s.h && s.geometry != Geometry::RZ)
    throw SceneError("resolution.projectile_h: a projectile finer than the sand is built in geometry \"rz\" only "
                     "(give h, or leave it out, for 3d)");
  if (s.graded() && s.projectile.present && s.graded_radius < 2.0 * s.projectile.radius)
    throw SceneError("resolution.graded_radius = " + std::to_string(s.graded_radius) +
                     " must be at least twice projectile.radius (the fine lattice holds the crater)");
  if (s.graded() && !s.run.allow_small_target) {
    // The crater and its rim (fitted out to 1.6 apparent radii) are measured on the fine lattice.
    const CraterPrediction crater = predictCrater(s);
    if (crater.known && s.graded_radius < kGradedOverCrater * crater.radius) {
      char msg[320];
      std::snprintf(msg, sizeof msg,
                    "resolution.graded_radius = %.4g m is below %g x the predicted crater radius %.3g m (the crater "
                    "is measured on the fine lattice): give at least %.3g m, or set run.allow_small_target",
                    s.graded_radius, kGradedOverCrater, crater.radius, kGradedOverCrater * crater.radius);
      throw SceneError(msg);
    }
  }
  const std::string too_big = resourceProblem(s);
  if (!too_big.empty()) throw SceneError(too_big);
}

Scene parseScene(const nlohmann::json& j) {
  Scene s = readScene(j);
  resolveScene(s);
  checkScene(s);
  return s;
}

nlohmann::json sceneJson(const std::string& file, const std::vector<std::string>& overrides) {
  nlohmann::json j = parseJsonFile(file);
  for (const auto& o : overrides) applyOverride(j, o);
  return j;
}

Scene loadScene(const std::string& file, const std::vector<std::string>& overrides) {
  return parseScene(sceneJson(file, overrides));
}

}  // namespace crater
