#include "scene/lattice.hpp"

#include <algorithm>
#include <cmath>

namespace crater {

LatticeAxis latticeAxis(double half, double h, bool positive_only) {
  // The points of k in [-n, n) (or [0, n)) within half + 1e-12 h: a contiguous range, found
  // from both ends.
  LatticeAxis a;
  a.h = h;
  const long n = long(std::ceil(half / h)) + 1;
  auto keep = [&](long k) { return std::abs(a.at(k)) <= half + 1e-12 * h; };
  a.first = positive_only ? 0 : -n;
  a.last = n - 1;
  while (a.first <= a.last && !keep(a.first)) ++a.first;
  while (a.last >= a.first && !keep(a.last)) --a.last;
  return a;
}

std::vector<double> latticeCoordinates(const LatticeAxis& a) {
  std::vector<double> c;
  c.reserve(size_t(std::max(a.size(), 0L)));
  for (long k = a.first; k <= a.last; ++k) c.push_back(a.at(k));
  return c;
}

Placement classify(const TargetSpec& T, double x, double y, double z) {
  Placement p;
  const double d = -z;  // depth below the free surface
  const double rh = std::sqrt(x * x + y * y);
  switch (T.shape) {
    case TargetShape::Hemisphere: {
      const double r = std::sqrt(rh * rh + z * z);
      p.inside = r <= T.radius && d >= 0.0;
      p.fixed = T.walls == WallKind::Shell ? r > T.radius - T.shell : d > T.radius - T.shell;
      break;
    }
    case TargetShape::Cylinder:
      if (T.walls == WallKind::SlipFloor) {  // the floor's layer replaced by the plane (slipFloorZ)
        p.inside = d <= T.depth - T.shell && rh <= T.radius;
        break;
      }
      // A floor wider than the cylinder: its fixed layer reaches floor_radius.
      p.inside = d <= T.depth && (rh <= T.radius || (rh <= T.floor_radius && d > T.depth - T.shell));
      p.fixed = d > T.depth - T.shell || (T.walls == WallKind::Shell && rh > T.radius - T.shell);
      break;
    case TargetShape::Box: {
      const double hx = 0.5 * T.size_x, hy = 0.5 * T.size_y;
      const bool slip = T.walls == WallKind::SlipFloor;
      p.inside = std::abs(x) <= hx && std::abs(y) <= hy && d <= (slip ? T.depth - T.shell : T.depth);
      const bool side = !T.periodic && T.walls == WallKind::Shell &&
                        (std::abs(x) > hx - T.shell || std::abs(y) > hy - T.shell);
      p.fixed = (!slip && d > T.depth - T.shell) || side;
      break;
    }
  }
  return p;
}

double slipFloorZ(const TargetSpec& T, double h) {
  // The lowest lattice layer (k + 1/2) h at or above depth - shell (classify's test), and the
  // face half a spacing below it: the mirror images of that layer then sit where the fixed
  // floor's top layer would.
  long k = long(std::floor((T.depth - T.shell) / h - 0.5)) + 1;
  while (k >= 0 && (double(k) + 0.5) * h > T.depth - T.shell) --k;
  return -(double(k) + 1.0) * h;
}

double targetReach(const TargetSpec& T) { return std::max(T.radius, T.floor_radius); }
double targetHalfX(const TargetSpec& T) { return T.shape == TargetShape::Box ? 0.5 * T.size_x : targetReach(T); }
double targetHalfY(const TargetSpec& T) { return T.shape == TargetShape::Box ? 0.5 * T.size_y : targetReach(T); }
double targetDepth(const TargetSpec& T) { return T.shape == TargetShape::Hemisphere ? T.radius : T.depth; }

bool insideProjectile(const ProjectileSpec& p, double x, double y, long k, double h) {
  const double rh2 = x * x + y * y;
  if (p.shape == "sphere") {
    const double dz = (double(k) + 0.5) * h - p.radius;
    return rh2 + dz * dz <= p.radius * p.radius * (1 + 1e-12);
  }
  return rh2 <= p.radius * p.radius * (1 + 1e-12);
}

long projectileLayers(const ProjectileSpec& p, double h) {
  const double height = p.shape == "sphere" ? 2.0 * p.radius : p.height;
  long k = 0;
  while ((double(k) + 0.5) * h <= height + 1e-9 * h || k == 0) ++k;
  return k;
}

}  // namespace crater
