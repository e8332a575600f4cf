#include "scene/setup.hpp"

#include <cmath>
#include <cstdint>

#include "scene/graded_lattice.hpp"
#include "scene/graded_lattice_3d.hpp"
#include "scene/lattice.hpp"
#include "util/config_reader.hpp"

namespace crater {

bool outsideContainer(const TargetSpec& T, const Vec3& x) {
  const double d = -x.z();
  if (d <= 0.0) return false;  // above the surface: ejecta, not a leak
  const double rh = std::hypot(x.x(), x.y());
  const bool side_walls = T.walls == WallKind::Shell;
  switch (T.shape) {
    case TargetShape::Hemisphere:
      return side_walls ? std::hypot(rh, d) > T.radius : d > T.radius;
    case TargetShape::Cylinder:
      if (T.walls == WallKind::SlipFloor) return false;  // the plane reflects (applyBoundaries)
      return d > T.depth || (side_walls && rh > T.radius);
    case TargetShape::Box:
      return (T.walls != WallKind::SlipFloor && d > T.depth) || (side_walls && !T.periodic &&
                             (std::abs(x.x()) > 0.5 * T.size_x || std::abs(x.y()) > 0.5 * T.size_y));
  }
  return false;
}

double wallThickness(const Scene& s) { return std::max(s.target.shell, s.h); }

namespace {
/// SplitMix64 (Steele, Lea & Flood 2014): a counter-based generator, so particle n's jitter
/// depends only on (seed, n), whatever else is built or in which order threads run.
uint64_t splitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
/// Uniform in [-1, 1) from the n-th draw of stream `seed`.
double jitterDraw(long seed, uint64_t n) {
  const uint64_t bits = splitMix64(splitMix64(uint64_t(seed)) ^ (n * 0xd1b54a32d192ed03ULL));
  return double(bits >> 11) * 0x1.0p-52 - 1.0;
}
}  // namespace

namespace {
/// The graded target (graded_lattice.hpp, r-z; graded_lattice_3d.hpp): each particle's mass
/// from its area (a ring's) or volume, its smoothing length its spacing, the wall
/// (wallThickness) in two layers at least.
void buildGradedTarget(const Scene& s, const Material& m, Particles& P) {
  const TargetSpec& T = s.target;  // a hemisphere (checkScene)
  const double rho0 = m.granular.rho0();
  uint64_t draws = 0;
  TargetSpec here = T;
  here.shell = wallThickness(s);  // its rings in two layers at least (gradedPoints)
  if (s.geometry != Geometry::RZ) {
    for (const GradedPoint3d& g : gradedPoints3d(s, T.radius, here.shell)) {
      const Placement pl = classify(here, g.x, g.y, g.z);
      if (!pl.inside) continue;
      Vec3 at(g.x, g.y, g.z);
      if (s.jitter > 0.0 && !pl.fixed)
        for (int a = 0; a < 3; ++a) at[a] += s.jitter * g.spacing * jitterDraw(s.seed, draws++);
      const double rho = m.granular.density(rho0 * s.gravity * (-g.z));  // lithostatic, docs/model.md 5
      P.add(at, Vec3::Zero(), rho, rho * g.volume, kTargetMaterial, pl.fixed, kTarget, g.spacing);
    }
    return;
  }
  for (const GradedPoint& g : gradedPoints(s, T.radius, here.shell)) {
    const Placement pl = classify(here, g.r, 0.0, g.z);
    if (!pl.inside) continue;
    Vec3 at(g.r, 0.0, g.z);
    if (s.jitter > 0.0 && !pl.fixed) {
      at.x() += s.jitter * g.spacing * jitterDraw(s.seed, draws++);
      at.z() += s.jitter * g.spacing * jitterDraw(s.seed, draws++);
    }
    const double rho = m.granular.density(rho0 * s.gravity * (-g.z));  // lithostatic, docs/model.md 5
    P.add(at, Vec3::Zero(), rho, 2.0 * M_PI * at.x() * rho * g.area, kTargetMaterial, pl.fixed, kTarget, g.spacing);
  }
}
}  // namespace

void buildTarget(const Scene& s, const Material& m, Particles& P) {
  if (s.graded()) return buildGradedTarget(s, m, P);
  TargetSpec T = s.target;
  T.shell = wallThickness(s);
  const double h = s.h;
  const bool rz = s.geometry == Geometry::RZ;
  const double half_x = targetHalfX(T), half_y = targetHalfY(T), depth = targetDepth(T);
  // Periodic boxes tile exactly: the lattice spans [-L/2, L/2) with no overlap at the seam.
  const auto xs = latticeCoordinates(latticeAxis(half_x, h, rz || s.symmetry_x));
  const auto ys = rz ? std::vector<double>{0.0} : latticeCoordinates(latticeAxis(half_y, h, s.symmetry_y));
  const double rho0 = m.granular.rho0();
  uint64_t draws = 0;  // the jitter's draw counter, in build order
  for (long k = 0;; ++k) {
    const double z = -(double(k) + 0.5) * h;
    if (-z > depth) break;
    // Lithostatic start: P = rho_0 g d, density from the inverse granular law (docs/model.md 5).
    const double rho = m.granular.density(rho0 * s.gravity * (-z));
    for (double y : ys) {
      for (double x : xs) {
        const Placement pl = classify(T, x, y, z);
        if (!pl.inside) continue;
        Vec3 at(x, y, z);
        if (s.jitter > 0.0 && !pl.fixed) {
          // The wall stays on the lattice; a ring keeps the mass of its own radius.
          at.x() += s.jitter * h * jitterDraw(s.seed, draws++);
          at.z() += s.jitter * h * jitterDraw(s.seed, draws++);
          if (!rz) at.y() += s.jitter * h * jitterDraw(s.seed, draws++);
        }
        const double mass = rz ? 2.0 * M_PI * at.x() * rho * h * h : rho * h * h * h;
        P.add(at, Vec3::Zero(), rho, mass, kTargetMaterial, pl.fixed, kTarget, h);
      }
    }
  }
}

size_t buildProjectile(const Scene& s, const Material& m, Particles& P) {
  const auto& pr = s.projectile;
  if (!pr.present) return 0;
  const double h = s.projectileSpacing();  // its lattice and smoothing length (docs/model.md 1c)
  const bool rz = s.geometry == Geometry::RZ;
  const double rho = m.referenceDensity();
  const double th = pr.angle_deg * M_PI / 180.0;
  const Vec3 vel = pr.speed * Vec3(std::cos(th), 0.0, -std::sin(th));
  // Lowest layer one spacing above the target's top layer (at -h/2): the faces touch.
  const double z0 = 0.5 * h;
  const long layers = projectileLayers(pr, h);
  const auto xs = latticeCoordinates(latticeAxis(pr.radius, h, rz || s.symmetry_x));
  const auto ys = rz ? std::vector<double>{0.0} : latticeCoordinates(latticeAxis(pr.radius, h, s.symmetry_y));
  size_t added = 0;
  const size_t first = P.size();
  for (long k = 0; k < layers; ++k) {
    const double zc = z0 + double(k) * h;
    for (double y : ys)
      for (double x : xs) {
        if (!insideProjectile(pr, x, y, k, h)) continue;
        const double mass = rz ? 2.0 * M_PI * x * rho * h * h : rho * h * h * h;
        P.add(Vec3(x, y, zc), vel, rho, mass, kProjectileMaterial, false, kProjectile, h);
        ++added;
      }
  }
  if (added == 0) {
    // The projectile is narrower than the lattice (h >= about 1.4 r_p; docs/model.md 8 says the crater
    // does not converge there, and crater run warns). It is represented by the lattice points
    // nearest its axis, layer by layer (their masses are set below).
    const std::vector<double> near_x = rz || s.symmetry_x ? std::vector<double>{0.5 * h} : std::vector<double>{-0.5 * h, 0.5 * h};
    const std::vector<double> near_y = rz ? std::vector<double>{0.0}
                                          : (s.symmetry_y ? std::vector<double>{0.5 * h} : std::vector<double>{-0.5 * h, 0.5 * h});
    for (long k = 0; k < layers; ++k)
      for (double y : near_y)
        for (double x : near_x) {
          P.add(Vec3(x, y, z0 + double(k) * h), vel, rho, 1.0, kProjectileMaterial, false, kProjectile, h);
          ++added;
        }
  }
  // The body's mass is its nominal rho V (the m_p of the pi groups, docs/model.md 7), whatever the
  // lattice: the lattice points inside a cylinder of radius r_p ~ h cover from 46% (rz, h = 0.387
  // cm, r_p = 0.5 cm: one ring standing for r < h, two layers for a 1 cm height) to 127% (3d,
  // h = r_p = 0.5 cm: four columns of h^2 for an area pi r_p^2) of its volume. The particles
  // keep their lattice mass ratios (a ring's mass grows with its radius) and the reference
  // density, so their volumes m / rho scale by the same factor; momentum and impact energy are
  // then the scene's.
  double lattice_mass = 0.0;
  for (size_t i = first; i < P.size(); ++i) lattice_mass += P.mass[i];
  const double scale = rho * pr.volume() * s.modelledFraction() / lattice_mass;
  for (size_t i = first; i < P.size(); ++i) P.mass[i] *= scale;
  return added;
}

SolverConfig solverConfigFor(const Scene& s, const Material& target) {
  SolverConfig c;
  c.geometry = s.geometry;
  c.h = s.h;
  c.variable_h = s.variableH();
  c.support = s.support;
  c.gravity = s.gravity;
  c.alpha = s.alpha;
  c.beta = s.beta;
  c.viscosity_switch = s.viscosity_switch && s.alpha > 0.0;
  c.balsara_limiter = c.viscosity_switch && s.balsara_limiter;
  c.visc_factor_min = s.alpha > 0.0 ? s.alpha_min / s.alpha : 1.0;
  c.switch_decay = s.switch_decay;
  c.cfl = s.run.cfl;
  c.kernel_correction = s.kernel_correction;
  c.correct_projectile = s.correct_projectile;
  c.neighbour_signal = s.individual_steps;
  c.tensionless_contact = s.tensionless_contact;
  c.mass_continuity = s.mass_continuity;
  c.corrected_continuity = s.corrected_continuity;
  c.density_floor = s.density_floor;
  // Floor: the bulk sound speed at the lithostatic pressure one smoothing length deep (docs/model.md 3).
  const double rho0 = target.granular.rho0();
  const double pf = std::max(rho0 * s.gravity * s.h, 1.0);
  c.c_floor = target.granular.bulk_sound_speed(pf, target.granular.density(pf));
  if (s.geometry == Geometry::RZ) c.ghosts.push_back({GhostRule::Mirror, 0, 0.0, 0.0});
  if (s.symmetry_x) c.ghosts.push_back({GhostRule::Mirror, 0, 0.0, 0.0});
  if (s.symmetry_y) c.ghosts.push_back({GhostRule::Mirror, 1, 0.0, 0.0});
  if (s.target.walls == WallKind::SlipFloor) {
    // A frictionless floor (docs/model.md 5): the mirror images of the particles near it, last,
    // so that the images of the axis or symmetry ghosts are made as well.
    TargetSpec T = s.target;
    T.shell = wallThickness(s);
    const double z = slipFloorZ(T, s.h);
    c.ghosts.push_back({GhostRule::Mirror, 2, z, 0.0});
  }
  if (s.target.periodic) {
    // latticeAxis puts n = floor(half/h + 1/2) points per side: the periodic width is 2 n h.
    const double hx = 0.5 * s.target.size_x, hy = 0.5 * s.target.size_y;
    const double Lx = 2.0 * std::floor(hx / s.h + 0.5) * s.h, Ly = 2.0 * std::floor(hy / s.h + 0.5) * s.h;
    c.ghosts.push_back({GhostRule::Periodic, 0, -0.5 * Lx, 0.5 * Lx});
    c.ghosts.push_back({GhostRule::Periodic, 1, -0.5 * Ly, 0.5 * Ly});
  }
  return c;
}

}  // namespace crater
