#include "scene/graded_lattice.hpp"

#include <algorithm>
#include <cmath>

#include "sph/kernel.hpp"

namespace crater {

namespace {

/// The planar Shepard sum sum_j A_j W(r_ij, h_ij) of the infinite square lattice (h = spacing):
/// below 1 by the kernel's truncation at support * h.
double squareLatticeShepard(double support) {
  const double rc = support * (1.0 + GaussianKernel::kTieTolerance);
  double sum = 0.0;
  const int n = int(std::ceil(rc));
  for (int a = -n; a <= n; ++a)
    for (int b = -n; b <= n; ++b)
      if (a * a + b * b < rc * rc) sum += std::exp(-double(a * a + b * b)) / M_PI;
  return sum;
}

/// The points sorted by z, for neighbour windows (the points are few: rz only).
struct ZOrder {
  std::vector<size_t> order;
  std::vector<double> z;
  explicit ZOrder(const std::vector<GradedPoint>& pts) : order(pts.size()), z(pts.size()) {
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return pts[a].z < pts[b].z; });
    for (size_t k = 0; k < order.size(); ++k) z[k] = pts[order[k]].z;
  }
  /// f(j) for every point j with |z_j - z| <= span.
  template <class F>
  void around(double z0, double span, F&& f) const {
    for (size_t k = size_t(std::lower_bound(z.begin(), z.end(), z0 - span) - z.begin()); k < z.size() && z[k] <= z0 + span; ++k)
      f(order[k]);
  }
};

/// The points from the junction outward whose kernel sees a whole neighbourhood: not within
/// a kernel of the free surface or of `extent`. The square lattice inside is left as it is.
/// With a contact zone, also its shells and both of their junctions (those deeper than a kernel
/// of h: nearer the surface the truncated sums have no lattice value to be brought to).
std::vector<size_t> junctionAndShells(const std::vector<GradedPoint>& pts, const Scene& s, double extent) {
  const double rc = s.support * (1.0 + GaussianKernel::kTieTolerance), reach = rc * s.h_far;
  const double c_in = s.contact_radius - rc * s.contact_h, c_out = contactZoneOuterRadius(s) + rc * s.h;
  std::vector<size_t> out;
  for (size_t i = 0; i < pts.size(); ++i) {
    const double d = std::hypot(pts[i].r, pts[i].z);
    const bool contact = s.contactZone() && d > c_in && d < c_out && -pts[i].z > rc * s.h;
    if ((d > s.graded_radius - rc * s.h && -pts[i].z > reach && d < extent - reach) || contact) out.push_back(i);
  }
  return out;
}

/// Shells of the given spacings from radius `edge` outward (gradedPoints).
double addShells(std::vector<GradedPoint>& pts, double edge, const std::vector<double>& spacings) {
  for (double sp : spacings) {
    const double rho = edge + 0.5 * sp;
    const long n = std::max(1L, long(std::lround(0.5 * M_PI * rho / sp)));
    const double dtheta = 0.5 * M_PI / double(n), area = sp * rho * dtheta;
    for (long j = 0; j < n; ++j) {
      const double th = (double(j) + 0.5) * dtheta;
      pts.push_back({rho * std::cos(th), -rho * std::sin(th), area, std::sqrt(area)});
    }
    edge += sp;
  }
  return edge;
}

/// The square lattice of spacing h at distances in (inner, outer] from the impact point.
void addSquare(std::vector<GradedPoint>& pts, double h, double inner, double outer) {
  for (long k = 0;; ++k) {
    const double z = -(double(k) + 0.5) * h;
    if (-z > outer) break;
    for (long i = 0;; ++i) {
      const double r = (double(i) + 0.5) * h, d = std::hypot(r, z);
      if (d > outer) break;
      if (d > inner) pts.push_back({r, z, h * h, h});
    }
  }
}

/// The shells' rings sit in a pattern between the square and the hexagonal one (the angular
/// offset of consecutive shells varies), where h = sqrt(area) leaves the truncated kernel's
/// gradient moment at 0.84 against the square lattice's 0.906 (measured): the wave would slow
/// by the ratio. Their spacing is the mean distance to their 4 nearest neighbours instead, the
/// square lattice's own h (moment 0.90 on the shells, measured).
void neighbourSpacing(std::vector<GradedPoint>& pts, const std::vector<size_t>& fix, const ZOrder& zo, double h_far) {
  std::vector<double> spacing(fix.size());
  for (size_t q = 0; q < fix.size(); ++q) {
    const GradedPoint& a = pts[fix[q]];
    std::vector<double> d;
    zo.around(a.z, 2.0 * h_far, [&](size_t j) {
      for (double br : {pts[j].r, -pts[j].r}) {  // the axis mirrors the lattice
        const double r = std::hypot(a.r - br, a.z - pts[j].z);
        if (r > 0.0) d.push_back(r);
      }
    });
    std::partial_sort(d.begin(), d.begin() + 4, d.end());
    spacing[q] = 0.25 * (d[0] + d[1] + d[2] + d[3]);
  }
  for (size_t q = 0; q < fix.size(); ++q) pts[fix[q]].spacing = spacing[q];
}

/// The junction of the square lattice with the first shells is a staircase, with gaps and
/// crowding of up to h / 2 that leave the kernel sum 0.85-1.08 of the lattice's (measured),
/// a density step a wave reflects from. Each listed point gets the area that brings its planar
/// Shepard sum sum_j A_j W(r_ij, h_ij) (the axis mirrored) to the square lattice's, by three
/// Jacobi sweeps.
void normaliseAreas(std::vector<GradedPoint>& pts, const std::vector<size_t>& fix, const ZOrder& zo, const Scene& s) {
  const double target = squareLatticeShepard(s.support), rc = s.support * (1.0 + GaussianKernel::kTieTolerance);
  for (int sweep = 0; sweep < 3; ++sweep) {
    std::vector<double> scale(fix.size());
    for (size_t q = 0; q < fix.size(); ++q) {
      const GradedPoint& a = pts[fix[q]];
      double sum = 0.0;
      zo.around(a.z, rc * s.h_far, [&](size_t j) {
        const GradedPoint& b = pts[j];
        const double hab = 0.5 * (a.spacing + b.spacing), dz = a.z - b.z;
        for (double br : {b.r, -b.r}) {  // the point and its image through the axis
          const double r2 = (a.r - br) * (a.r - br) + dz * dz;
          if (r2 < rc * rc * hab * hab) sum += b.area * std::exp(-r2 / (hab * hab)) / (M_PI * hab * hab);
        }
      });
      scale[q] = target / sum;
    }
    for (size_t q = 0; q < fix.size(); ++q) pts[fix[q]].area *= scale[q];
  }
}

}  // namespace

std::vector<double> gradedShellSpacings(const Scene& s, double extent, double wall) {
  const double h = s.h;
  std::vector<double> out;
  double spacing = h, edge = s.graded_radius;
  const double wall_start = extent - wall;
  while (edge < wall_start * (1.0 - 1e-12)) {
    spacing = std::min(spacing * s.grading_ratio, s.h_far);
    // The last graded shell ends where the wall begins (one thinner shell, or a wider one when
    // the rest would be thinner than h).
    if (wall_start - edge < spacing + h) spacing = wall_start - edge;
    out.push_back(spacing);
    edge += spacing;
  }
  // The container wall (the last `wall` of the radius) in layers of about h, at least two, as
  // tight as the uniform lattice's (one layer of coarse rings would hold the sand back loosely).
  if (wall > 0.0) {
    const long layers = std::max(2L, std::lround((extent - edge) / h));
    const double sp = (extent - edge) / double(layers);
    for (long k = 0; k < layers; ++k) out.push_back(sp);
  }
  return out;
}

std::vector<double> contactShellSpacings(const Scene& s) {
  std::vector<double> out;
  if (!s.contactZone()) return out;
  double spacing = s.contact_h;
  while (spacing < s.h) {
    spacing = std::min(spacing * s.grading_ratio, s.h);
    out.push_back(spacing);
  }
  return out;
}

double contactZoneOuterRadius(const Scene& s) {
  double edge = s.contact_radius;
  for (double sp : contactShellSpacings(s)) edge += sp;
  return edge;
}

std::vector<GradedPoint> gradedPoints(const Scene& s, double extent, double wall) {
  std::vector<GradedPoint> pts;
  const double h = s.h, Rg = std::min(s.graded_radius, extent);
  // The square lattice inside Rg: its points cover, on average, the quarter disk of radius Rg
  // (the lattice-point count of a disk is its area / h^2 to within its perimeter / h). With a
  // contact zone, the lattice of contact_h within contact_radius, its shells (each a whole
  // number of rings, as below) and the lattice of h beyond them; the junctions' areas are
  // normalised below as the outer one's.
  if (s.contactZone()) {
    addSquare(pts, s.contact_h, -1.0, std::min(s.contact_radius, Rg));
    addSquare(pts, h, addShells(pts, s.contact_radius, contactShellSpacings(s)), Rg);
  } else {
    addSquare(pts, h, -1.0, Rg);
  }
  // Shells (gradedShellSpacings): each centred half its spacing s beyond the last one's outer
  // edge, N = round(pi rho / (2 s)) rings at angles (j + 1/2) pi / (2 N) from the surface, each
  // owning pi rho s / (2 N) of the shell's area.
  addShells(pts, s.graded_radius, gradedShellSpacings(s, extent, wall));
  const std::vector<size_t> fix = junctionAndShells(pts, s, extent - wall);
  const ZOrder zo(pts);
  neighbourSpacing(pts, fix, zo, s.h_far);
  normaliseAreas(pts, fix, zo, s);
  return pts;
}

}  // namespace crater
