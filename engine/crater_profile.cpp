#include "crater_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crater {

SurfaceProfile surfaceProfile(const Particles& P, const std::vector<int>& neighbours, const ProfileOptions& o) {
  SurfaceProfile prof;
  prof.bin = o.bin;
  const size_t nb = size_t(std::ceil(o.r_max / o.bin));
  std::vector<std::vector<double>> col(nb);
  for (size_t i = 0; i < P.size(); ++i) {
    if (P.body[i] != kTarget || P.fixed[i]) continue;
    if (neighbours[i] < o.min_neighbours) continue;  // isolated: airborne
    const Vec3& x = P.x[i];
    const double r = std::hypot(x.x(), x.y());  // horizontal distance from the impact axis
    const size_t b = size_t(r / o.bin);
    if (b < nb) col[b].push_back(x.z());
  }
  prof.r.resize(nb);
  prof.z.assign(nb, std::numeric_limits<double>::quiet_NaN());
  for (size_t b = 0; b < nb; ++b) {
    prof.r[b] = (double(b) + 0.5) * o.bin;
    auto& c = col[b];
    if (c.empty()) continue;
    std::sort(c.begin(), c.end(), std::greater<double>());
    // The surface is the highest particle that sits on a connected column: a particle (or clump)
    // above a vertical gap wider than max_gap is in flight.
    size_t k = 0;
    while (k + 1 < c.size() && c[k] - c[k + 1] > o.max_gap) ++k;
    prof.z[b] = c[k];
  }
  // A bin standing more than two bin widths above both neighbours is steeper than 63 degrees on
  // both sides: no resting sand heap is (the angle of repose is about 35 degrees). It is a column
  // still in flight (e.g. the central jet) and is not part of the surface.
  std::vector<double> z = prof.z;
  for (size_t b = 0; b < nb; ++b) {
    if (!std::isfinite(z[b])) continue;
    double nbr = -std::numeric_limits<double>::infinity();
    if (b > 0 && std::isfinite(z[b - 1])) nbr = std::max(nbr, z[b - 1]);
    if (b + 1 < nb && std::isfinite(z[b + 1])) nbr = std::max(nbr, z[b + 1]);
    if (std::isfinite(nbr) && z[b] - nbr > 2.0 * o.bin) prof.z[b] = std::numeric_limits<double>::quiet_NaN();
  }
  return prof;
}

CraterPlanform measurePlanform(const Particles& P, const std::vector<int>& neighbours, const ProfileOptions& o,
                               double level, bool mirror_x, bool mirror_y) {
  const long n = long(std::ceil(o.r_max / o.bin));
  const long ny0 = mirror_y ? 0 : -n;
  const size_t nx = size_t(2 * n), ny = size_t(n - ny0);
  std::vector<std::vector<double>> col(nx * ny);
  for (size_t i = 0; i < P.size(); ++i) {
    if (P.body[i] != kTarget || P.fixed[i] || neighbours[i] < o.min_neighbours) continue;
    const long ix = long(std::floor(P.x[i].x() / o.bin)) + n, iy = long(std::floor(P.x[i].y() / o.bin)) - ny0;
    if (ix < 0 || iy < 0 || ix >= long(nx) || iy >= long(ny)) continue;
    col[size_t(ix) * ny + size_t(iy)].push_back(P.x[i].z());
  }
  CraterPlanform pf;
  double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
  for (size_t ix = 0; ix < nx; ++ix)
    for (size_t iy = 0; iy < ny; ++iy) {
      auto& c = col[ix * ny + iy];
      if (c.empty()) continue;
      const double xc = (double(long(ix) - n) + 0.5) * o.bin, yc = (double(long(iy) + ny0) + 0.5) * o.bin;
      if (std::hypot(xc, yc) > 0.9 * o.r_max) continue;  // away from the container wall
      std::sort(c.begin(), c.end(), std::greater<double>());
      size_t k = 0;
      while (k + 1 < c.size() && c[k] - c[k + 1] > o.max_gap) ++k;
      if (c[k] >= level - 0.5 * o.bin) continue;
      ++pf.cells;
      xmin = std::min(xmin, xc); xmax = std::max(xmax, xc);
      ymin = std::min(ymin, yc); ymax = std::max(ymax, yc);
    }
  if (pf.cells == 0) return pf;
  pf.found = true;
  pf.x_min = xmin - 0.5 * o.bin;
  pf.x_max = xmax + 0.5 * o.bin;
  if (mirror_x) pf.x_min = -pf.x_max;
  pf.downrange = pf.x_max - pf.x_min;
  pf.y_max = std::max(std::abs(ymin), std::abs(ymax)) + 0.5 * o.bin;
  pf.crossrange = mirror_y ? 2.0 * (ymax + 0.5 * o.bin) : (ymax - ymin) + o.bin;
  return pf;
}

CraterMetrics measureCrater(const SurfaceProfile& initial, const SurfaceProfile& fin) {
  CraterMetrics m;
  const size_t n = std::min(initial.z.size(), fin.z.size());
  // Pre-impact level: the mean initial surface (flat target).
  double level = 0.0;
  int cnt = 0;
  for (size_t b = 0; b < n; ++b)
    if (std::isfinite(initial.z[b])) { level += initial.z[b]; ++cnt; }
  if (cnt == 0) return m;
  level /= cnt;
  // Highest point of the rim (MODEL.md 6): going outward from the crater's interior (below the
  // pre-impact level), the first maximum above the level whose outer flank then falls by at
  // least half its height above the level. A higher bump further out is landed ejecta, not the
  // rim (the reference rz run has a 5.0 mm ejecta ring at 7.1 cm beyond a 3.6 mm rim at 4.5 cm,
  // with the surface between falling to 0.5 mm). Without such a maximum (no crater yet, or a
  // crater that fills the target) the highest point anywhere is taken, within the inner 90% of
  // the profile (away from the container wall). "Interior" means below the level by more than
  // a quarter bin (one bin = h): the undisturbed surface sits within ~0.15 h of it.
  const size_t end = size_t(0.9 * double(n));
  size_t best = n;
  double top = -std::numeric_limits<double>::infinity();
  bool inside = false, accepted = false;
  for (size_t b = 1; b < end && !accepted; ++b) {
    if (!std::isfinite(fin.z[b])) continue;
    if (!inside) {
      inside = fin.z[b] < level - 0.25 * fin.bin;
      continue;
    }
    if (fin.z[b] > top) {
      top = fin.z[b];
      best = b;
    } else if (top > level && fin.z[b] < top - 0.5 * (top - level)) {
      accepted = true;
    }
  }
  if (!accepted) {
    best = n;
    top = -std::numeric_limits<double>::infinity();
  }
  if (best == n)
    for (size_t b = 1; b < end; ++b)
      if (std::isfinite(fin.z[b]) && fin.z[b] > top) { top = fin.z[b]; best = b; }
  if (best == n) return m;
  double rr = fin.r[best];
  // Sub-bin position of the maximum from a parabola through the neighbouring bins.
  if (best > 0 && best + 1 < n && std::isfinite(fin.z[best - 1]) && std::isfinite(fin.z[best + 1])) {
    const double a = fin.z[best - 1], b = fin.z[best], c = fin.z[best + 1];
    const double den = a - 2 * b + c;
    // Only when the bin is a true local maximum (a neighbour may lie outside the searched range
    // and be higher); the vertex then lies within half a bin.
    if (den < 0 && a <= b && c <= b) rr += std::clamp(0.5 * fin.bin * (a - c) / den, -0.5 * fin.bin, 0.5 * fin.bin);
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (size_t b = 0; b <= best; ++b)
    if (std::isfinite(fin.z[b])) lowest = std::min(lowest, fin.z[b]);
  m.rim_radius = rr;
  m.rim_height = top - level;
  m.floor_z = lowest - level;
  m.depth = top - lowest;
  m.found = m.rim_height > 0.0;
  return m;
}

}  // namespace crater
