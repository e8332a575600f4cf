#include "scene/particle_count.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "scene/graded_lattice.hpp"
#include "scene/graded_lattice_3d.hpp"
#include "scene/lattice.hpp"
#include "scene/setup.hpp"

namespace crater {

namespace {

/// Lattice points beyond which the count is estimated from the volume, not counted row by row
/// (the row count takes about a second at 1e9).
constexpr double kExactLimit = 2e8;

/// How many indices of [lo, hi], taken in order of growing |x| (`step` +1 from the axis
/// outward, -1 inward from the negative side), pass `pred`, which holds near the axis and fails
/// beyond some |x| (the shapes are convex and symmetric about the axis).
template <class Pred>
long passing(long lo, long hi, int step, Pred pred) {
  if (lo > hi) return 0;
  const long a = step > 0 ? lo : hi;   // nearest the axis
  if (!pred(a)) return 0;
  long good = 0, bad = hi - lo + 1;    // offsets from a: good passes, bad fails (or past the end)
  while (bad - good > 1) {
    const long mid = (good + bad) / 2;
    (pred(a + step * mid) ? good : bad) = mid;
  }
  return good + 1;
}

/// Points of one row (fixed y, z) of an axis that pass `pred`.
template <class Pred>
long rowCount(const LatticeAxis& ax, Pred pred) {
  auto at = [&](long k) { return pred(ax.at(k)); };
  return passing(std::max(ax.first, 0L), ax.last, +1, at) + passing(ax.first, std::min(ax.last, -1L), -1, at);
}

/// The share of a fine step a particle of this spacing takes with individual steps. Its
/// Courant step (docs/model.md 1) is r = spacing / h fine steps, and the step bins round both
/// down to powers of two (block_integrator.cpp). Where the fine step falls within its bin is
/// not known before the run: averaged over it, a particle with r = 2^(n + f) (0 <= f < 1)
/// takes 2^-n (1 - f / 2) of the fine steps. So r = 1 counts 1, r = 2 counts 1/2. The sound
/// speed is the floor's for all (the bound).
double stepShare(double spacing, double h) {
  const double x = std::log2(spacing / h), n = std::floor(x);
  return std::exp2(-n) * (1.0 - 0.5 * (x - n));
}

/// A graded target's points, wall points and step-weighted points, from the points themselves.
/// A wall point steps at its pairs with the moving sand, h_ab (RateEvaluator::wallStepH): taken
/// here with the outermost moving shell, the sand beside the wall.
void countGradedTarget(const Scene& s, ParticleCount& c) {
  TargetSpec T = s.target;
  T.shell = wallThickness(s);
  struct Point {
    Placement p;
    double spacing, distance;
  };
  std::vector<Point> pts;
  if (s.geometry != Geometry::RZ) {
    for (const GradedPoint3d& g : gradedPoints3d(s, T.radius, T.shell))
      pts.push_back({classify(T, g.x, g.y, g.z), g.spacing, std::sqrt(g.x * g.x + g.y * g.y + g.z * g.z)});
  } else {
    for (const GradedPoint& g : gradedPoints(s, T.radius, T.shell))
      pts.push_back({classify(T, g.r, 0.0, g.z), g.spacing, std::hypot(g.r, g.z)});
  }
  double outer = -1.0, beside_wall = s.h;
  for (const Point& q : pts)
    if (q.p.inside && !q.p.fixed && q.distance > outer) outer = q.distance, beside_wall = q.spacing;
  for (const Point& q : pts) {
    if (!q.p.inside) continue;
    c.target += 1;
    c.wall += q.p.fixed;
    c.stepped += stepShare(q.p.fixed ? 0.5 * (q.spacing + beside_wall) : q.spacing, s.h);
  }
}

/// The target's points and wall points, row by row.
void countTarget(const Scene& s, ParticleCount& c) {
  if (s.graded()) return countGradedTarget(s, c);
  TargetSpec T = s.target;
  T.shell = wallThickness(s);
  const bool rz = s.geometry == Geometry::RZ;
  const LatticeAxis ax = latticeAxis(targetHalfX(T), s.h, rz || s.symmetry_x);
  const LatticeAxis ay = rz ? LatticeAxis{0, 0, 0.0} : latticeAxis(targetHalfY(T), s.h, s.symmetry_y);
  for (long k = 0;; ++k) {
    const double z = -(double(k) + 0.5) * s.h;
    if (-z > targetDepth(T)) break;
    for (long j = ay.first; j <= ay.last; ++j) {
      const double y = rz ? 0.0 : ay.at(j);
      const long in = rowCount(ax, [&](double x) { return classify(T, x, y, z).inside; });
      const long moving = rowCount(ax, [&](double x) {
        const Placement p = classify(T, x, y, z);
        return p.inside && !p.fixed;
      });
      c.target += double(in);
      c.wall += double(in - moving);
    }
  }
}

void countProjectile(const Scene& s, ParticleCount& c) {
  const ProjectileSpec& p = s.projectile;
  if (!p.present) return;
  const bool rz = s.geometry == Geometry::RZ;
  const double h = s.projectileSpacing();
  const LatticeAxis ax = latticeAxis(p.radius, h, rz || s.symmetry_x);
  const LatticeAxis ay = rz ? LatticeAxis{0, 0, 0.0} : latticeAxis(p.radius, h, s.symmetry_y);
  const long layers = projectileLayers(p, h);
  for (long k = 0; k < layers; ++k)
    for (long j = ay.first; j <= ay.last; ++j) {
      const double y = rz ? 0.0 : ay.at(j);
      c.projectile += double(rowCount(ax, [&](double x) { return insideProjectile(p, x, y, k, h); }));
    }
  // A projectile narrower than the lattice is carried by the points nearest its axis (setup.cpp).
  if (c.projectile == 0) c.projectile = double(layers) * (rz || s.symmetry_x ? 1 : 2) * (rz || s.symmetry_y ? 1 : 2);
}

/// From the volumes (3d) or areas (rz) of the bodies, for scenes too large to count.
void estimate(const Scene& s, ParticleCount& c) {
  const TargetSpec& T = s.target;
  const double h = s.h, f = s.modelledFraction();
  const bool rz = s.geometry == Geometry::RZ;
  double cells = 0.0, shell = 0.0;
  const double R = T.radius, D = targetDepth(T), w = wallThickness(s);
  const double F = targetReach(T);  // the floor's radius
  if (rz) {
    cells = (T.shape == TargetShape::Hemisphere ? 0.25 * M_PI * R * R : R * D) / (h * h);
    shell = (T.shape == TargetShape::Hemisphere ? 0.5 * M_PI * R * w : (F + D) * w) / (h * h);
  } else if (T.shape == TargetShape::Hemisphere) {
    cells = f * 2.0 / 3.0 * M_PI * R * R * R / (h * h * h);
    shell = f * 2.0 * M_PI * R * R * w / (h * h * h);
  } else {
    const double A = T.shape == TargetShape::Box ? T.size_x * T.size_y : M_PI * R * R;
    cells = f * A * D / (h * h * h);
    shell = f * (T.shape == TargetShape::Box ? A : M_PI * F * F) * w / (h * h * h);
  }
  // A floor wider than the cylinder: its ring beyond the cylinder.
  if (T.shape == TargetShape::Cylinder && F > R)
    cells += rz ? (F - R) * w / (h * h) : f * M_PI * (F * F - R * R) * w / (h * h * h);
  c.exact = false;
  c.target = cells;
  c.wall = T.walls == WallKind::SlipFloor ? 0.0 : std::min(shell, cells);
  const ProjectileSpec& p = s.projectile;
  if (p.present)
    c.projectile = std::max(1.0, rz ? p.radius * (p.shape == "sphere" ? 2 * p.radius : p.height) / (h * h)
                                    : f * p.volume() / (h * h * h));
}

/// Total memory of this machine (or of its cgroup, when smaller) [bytes].
double machineMemory() {
  double total = 0.0;
  std::ifstream m("/proc/meminfo");
  for (std::string key; m >> key;) {
    double kb = 0;
    m >> kb;
    if (key == "MemTotal:") { total = kb * 1024.0; break; }
    m.ignore(256, '\n');
  }
  std::ifstream cg("/sys/fs/cgroup/memory.max");
  double limit = 0;
  if (cg >> limit && limit > 0 && (total == 0 || limit < total)) total = limit;
  return total > 0 ? total : 4e9;
}

}  // namespace

ParticleCount countParticles(const Scene& s) {
  ParticleCount c;
  const bool rz = s.geometry == Geometry::RZ;
  const double h = s.h, hx = targetHalfX(s.target), hy = targetHalfY(s.target), d = targetDepth(s.target);
  const double nx = (rz || s.symmetry_x ? 1 : 2) * (hx / h + 1);
  const double ny = rz ? 1 : (s.symmetry_y ? 1 : 2) * (hy / h + 1);
  const double box = (d / h + 1) * nx * ny;  // the lattice points a row-by-row count visits
  if (box > kExactLimit && !s.graded()) {
    estimate(s, c);
  } else {
    countTarget(s, c);
    countProjectile(s, c);
  }
  c.total = c.target + c.projectile;
  // A uniform target steps at the fine step throughout; the projectile's particles (finer with
  // resolution.projectile_h, but few) are counted at it too.
  c.stepped = (s.graded() ? c.stepped : c.target) + c.projectile;
  // Per particle: the fields and their midpoint copy, two rate sets, the packed neighbour
  // data and the diagnostics (about 2.6 kB, measured 1.8-2.0 kB on the quick scenes), plus
  // 4 bytes per neighbour-list candidate for the run's and the settling's lists.
  const double reach = s.support + 0.3;
  const double candidates = rz ? M_PI * reach * reach : 4.0 / 3.0 * M_PI * reach * reach * reach;
  c.bytes = c.total * (2600.0 + 8.0 * candidates);
  return c;
}

double particleLimit(const Scene& s, const ParticleCount& c) {
  if (s.run.max_particles > 0) return double(s.run.max_particles);
  return std::floor(0.5 * machineMemory() / std::max(c.bytes / std::max(c.total, 1.0), 1.0));
}

std::string resourceProblem(const Scene& s) {
  const ParticleCount c = countParticles(s);
  const double limit = particleLimit(s, c);
  if (c.total <= limit) return "";
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "the scene makes %s%.3g particles (about %.3g GB) and this run allows %.3g (%s): use a coarser "
                "resolution.h or a smaller target, or raise the limit with run.max_particles (crater run "
                "--max-particles N)",
                c.exact ? "" : "about ", c.total, c.bytes / 1e9, limit,
                s.run.max_particles > 0 ? "run.max_particles" : "half of this machine's memory");
  return msg;
}

}  // namespace crater
