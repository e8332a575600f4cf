#include "scene/graded_lattice_3d.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "scene/graded_lattice.hpp"
#include "scene/lattice.hpp"
#include "sph/kernel.hpp"

namespace crater {

namespace {

/// The 3d Shepard sum sum_j V_j W(r_ij, h) of the infinite cubic lattice (h = spacing): below 1
/// by the kernel's truncation at support * h.
double cubicLatticeShepard(double support) {
  const double rc = support * (1.0 + GaussianKernel::kTieTolerance);
  const int n = int(std::ceil(rc));
  double sum = 0.0;
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      for (int c = -n; c <= n; ++c) {
        const double r2 = double(a * a + b * b + c * c);
        if (r2 < rc * rc) sum += std::exp(-r2) / std::pow(M_PI, 1.5);
      }
  return sum;
}

/// The points in cubic cells of side `cell` (the largest reach), and the images the scene's
/// mirror planes make of them: a neighbour j of point i is j itself or its mirror image.
class PointGrid {
 public:
  PointGrid(const std::vector<GradedPoint3d>& pts, double cell, bool sym_x, bool sym_y) : pts_(pts), cell_(cell) {
    images_.push_back({1, 1});
    if (sym_x) images_.push_back({-1, 1});
    if (sym_y) images_.push_back({1, -1});
    if (sym_x && sym_y) images_.push_back({-1, -1});
    lo_ = {0, 0, 0};
    std::array<double, 3> hi = {0, 0, 0};
    for (const GradedPoint3d& p : pts) {
      const double c[3] = {p.x, p.y, p.z};
      for (int a = 0; a < 3; ++a) lo_[a] = std::min(lo_[a], c[a]), hi[a] = std::max(hi[a], c[a]);
    }
    for (int a = 0; a < 3; ++a) n_[a] = long((hi[a] - lo_[a]) / cell_) + 1;
    cells_.assign(size_t(n_[0] * n_[1] * n_[2]), {});
    for (size_t i = 0; i < pts.size(); ++i) cells_[index(cellOf(pts[i].x, 0), cellOf(pts[i].y, 1), cellOf(pts[i].z, 2))].push_back(uint32_t(i));
  }
  /// f(j, dx, dy, dz) for every point j (or image) in the 27 cells about point a (so every one
  /// within `cell` of it, and some beyond), (dx, dy, dz) = a - j's position; a itself left out.
  template <class F>
  void around(const GradedPoint3d& a, F&& f) const {
    for (const auto& im : images_) {
      const double qx = im[0] * a.x, qy = im[1] * a.y;
      const long cx = cellOf(qx, 0), cy = cellOf(qy, 1), cz = cellOf(a.z, 2);
      for (long i = std::max(cx - 1, 0L); i <= std::min(cx + 1, n_[0] - 1); ++i)
        for (long j = std::max(cy - 1, 0L); j <= std::min(cy + 1, n_[1] - 1); ++j)
          for (long k = std::max(cz - 1, 0L); k <= std::min(cz + 1, n_[2] - 1); ++k)
            for (uint32_t b : cells_[index(i, j, k)]) {
              const GradedPoint3d& p = pts_[b];
              const double dx = a.x - im[0] * p.x, dy = a.y - im[1] * p.y, dz = a.z - p.z;
              if (dx * dx + dy * dy + dz * dz > 0.0) f(b, dx, dy, dz);
            }
    }
  }

 private:
  long cellOf(double c, int axis) const {
    return std::clamp(long(std::floor((c - lo_[axis]) / cell_)), 0L, n_[axis] - 1);
  }
  size_t index(long i, long j, long k) const { return size_t((i * n_[1] + j) * n_[2] + k); }
  const std::vector<GradedPoint3d>& pts_;
  double cell_;
  std::array<double, 3> lo_;
  std::array<long, 3> n_;
  std::vector<std::vector<uint32_t>> cells_;
  std::vector<std::array<int, 2>> images_;
};

/// The points from the junction outward whose kernel sees a whole neighbourhood (as in r-z):
/// not within a kernel of the free surface or of `extent`.
std::vector<size_t> junctionAndShells(const std::vector<GradedPoint3d>& pts, const Scene& s, double extent) {
  const double rc = s.support * (1.0 + GaussianKernel::kTieTolerance), reach = rc * s.h_far;
  std::vector<size_t> out;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double d = std::sqrt(pts[i].x * pts[i].x + pts[i].y * pts[i].y + pts[i].z * pts[i].z);
    if (d > s.graded_radius - rc * s.h && -pts[i].z > reach && d < extent - reach) out.push_back(i);
  }
  return out;
}

/// A shell point's spacing: the mean distance to its 6 nearest neighbours, the cubic lattice's
/// own h (the r-z lattice takes its 4 nearest for the square one, graded_lattice.cpp).
void neighbourSpacing(std::vector<GradedPoint3d>& pts, const std::vector<size_t>& fix, const PointGrid& grid) {
  std::vector<double> spacing(fix.size());
  for (size_t q = 0; q < fix.size(); ++q) {
    std::vector<double> d;
    grid.around(pts[fix[q]], [&](uint32_t, double dx, double dy, double dz) { d.push_back(std::sqrt(dx * dx + dy * dy + dz * dz)); });
    std::partial_sort(d.begin(), d.begin() + 6, d.end());
    spacing[q] = (d[0] + d[1] + d[2] + d[3] + d[4] + d[5]) / 6.0;
  }
  for (size_t q = 0; q < fix.size(); ++q) pts[fix[q]].spacing = spacing[q];
}

/// Each listed point's volume brings its Shepard sum sum_j V_j W(r_ij, h_ij) (mirror images
/// included) to the cubic lattice's, by three Jacobi sweeps: the junction's staircase otherwise
/// leaves a density step a wave reflects from (graded_lattice.cpp, the r-z case).
void normaliseVolumes(std::vector<GradedPoint3d>& pts, const std::vector<size_t>& fix, const PointGrid& grid,
                      const Scene& s) {
  const double target = cubicLatticeShepard(s.support), rc = s.support * (1.0 + GaussianKernel::kTieTolerance);
  const double norm = 1.0 / std::pow(M_PI, 1.5);
  for (int sweep = 0; sweep < 3; ++sweep) {
    std::vector<double> scale(fix.size());
    for (size_t q = 0; q < fix.size(); ++q) {
      const GradedPoint3d& a = pts[fix[q]];
      double sum = a.volume * norm / (a.spacing * a.spacing * a.spacing);  // the point itself
      grid.around(a, [&](uint32_t j, double dx, double dy, double dz) {
        const GradedPoint3d& b = pts[j];
        const double hab = 0.5 * (a.spacing + b.spacing), r2 = dx * dx + dy * dy + dz * dz;
        if (r2 < rc * rc * hab * hab) sum += b.volume * norm * std::exp(-r2 / (hab * hab)) / (hab * hab * hab);
      });
      scale[q] = target / sum;
    }
    for (size_t q = 0; q < fix.size(); ++q) pts[fix[q]].volume *= scale[q];
  }
}

/// The azimuth the mirror planes leave: [phi0, phi0 + span).
struct Azimuth {
  double phi0, span;
};
Azimuth azimuth(const Scene& s) {
  if (s.symmetry_x && s.symmetry_y) return {0.0, 0.5 * M_PI};
  if (s.symmetry_x) return {-0.5 * M_PI, M_PI};  // x >= 0
  if (s.symmetry_y) return {0.0, M_PI};          // y >= 0
  return {0.0, 2.0 * M_PI};
}

}  // namespace

std::vector<GradedPoint3d> gradedPoints3d(const Scene& s, double extent, double wall) {
  std::vector<GradedPoint3d> pts;
  const double h = s.h, Rg = s.graded_radius, inner = std::min(Rg, extent);
  // The cubic lattice inside Rg: the uniform target's own points (lattice.hpp).
  const auto xs = latticeCoordinates(latticeAxis(inner, h, s.symmetry_x));
  const auto ys = latticeCoordinates(latticeAxis(inner, h, s.symmetry_y));
  for (long k = 0;; ++k) {
    const double z = -(double(k) + 0.5) * h;
    if (-z > inner) break;
    for (double y : ys)
      for (double x : xs)
        if (std::sqrt(x * x + y * y + z * z) <= inner) pts.push_back({x, y, z, h * h * h, h});
  }
  // Shells (gradedShellSpacings): spacing sp from edge to edge + sp, in bands of depth angle
  // theta (from the surface) of about sp / rho, each cut in azimuth into cells of about sp; a
  // cell's volume is exact, (rho_out^3 - rho_in^3) / 3 dphi (sin theta_hi - sin theta_lo).
  const Azimuth az = azimuth(s);
  double edge = Rg;
  for (double sp : gradedShellSpacings(s, extent, wall)) {
    const double rho = edge + 0.5 * sp, shell = (std::pow(edge + sp, 3) - std::pow(edge, 3)) / 3.0;
    const long bands = std::max(1L, std::lround(0.5 * M_PI * rho / sp));
    const double dtheta = 0.5 * M_PI / double(bands);
    for (long j = 0; j < bands; ++j) {
      const double th = (double(j) + 0.5) * dtheta, rh = rho * std::cos(th);
      const long cells = std::max(1L, std::lround(az.span * rh / sp));
      const double dphi = az.span / double(cells);
      const double volume = shell * dphi * (std::sin((double(j) + 1.0) * dtheta) - std::sin(double(j) * dtheta));
      for (long c = 0; c < cells; ++c) {
        const double phi = az.phi0 + (double(c) + 0.5) * dphi;
        pts.push_back({rh * std::cos(phi), rh * std::sin(phi), -rho * std::sin(th), volume, std::cbrt(volume)});
      }
    }
    edge += sp;
  }
  const std::vector<size_t> fix = junctionAndShells(pts, s, extent - wall);
  const double reach = s.support * (1.0 + GaussianKernel::kTieTolerance) * s.h_far;
  const PointGrid grid(pts, reach, s.symmetry_x, s.symmetry_y);
  neighbourSpacing(pts, fix, grid);
  normaliseVolumes(pts, fix, grid, s);
  return pts;
}

}  // namespace crater
