#include "measure/crater_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "sph/kernel.hpp"

namespace crater {

namespace {

/// The top of one column of particles: its highest particle that sits on a connected column. A
/// particle (or clump) above a vertical gap wider than max_gap is in flight.
double columnTop(std::vector<double>& z, double max_gap) {
  std::sort(z.begin(), z.end(), std::greater<double>());
  size_t k = 0;
  while (k + 1 < z.size() && z[k] - z[k + 1] > max_gap) ++k;
  return z[k];
}

bool grounded(const Particles& P, const std::vector<int>& neighbours, const ProfileOptions& o, size_t i) {
  return P.body[i] == kTarget && !P.fixed[i] && neighbours[i] >= o.min_neighbours;  // else airborne
}


/// One column of the surface: the highest grounded target particle of an h-wide cell (3d) or
/// radial bin (rz), below any gap wider than max_gap.
struct SurfaceColumn {
  double x = 0.0, y = 0.0;  ///< cell centre [m] (rz: the bin centre radius, y = 0)
  double top = 0.0;         ///< surface height [m]
  double reach = 0.0;       ///< the farthest of its particles from the axis [m]
};

/// The colour field of the grounded particles near a column (docs: ProfileOptions::support),
/// and the height along the column's axis where it falls to half its lattice value.
class ColourField {
 public:
  ColourField(const ProfileOptions& o)
      : o_(o), kernel_(o.bin, o.support, o.rings ? 2 : 3), reach_(long(std::ceil(o.support))) {
    // The field inside a perfect lattice of spacing h (the bin): its sum over the lattice.
    const long k = reach_ + 1;
    double sum = 0.0;
    for (long i = -k; i <= k; ++i)
      for (long j = o.rings ? 0 : -k; j <= (o.rings ? 0 : k); ++j)
        for (long l = -k; l <= k; ++l) {
          const double d2 = (double(i * i) + double(j * j) + double(l * l)) * o.bin * o.bin;
          sum += volume() * kernel_.value(d2);
        }
    half_ = 0.5 * sum;
  }
  /// The surface height on the axis of column (ix, iy) of `cols` (nx x ny), from its top
  /// particle `top`: the highest point, scanning down from 2h above it in steps of h/8, where
  /// the field reaches half its lattice value (linear between the steps). `top` - h/2, the
  /// lattice's face, where it never does. Grains resting on the neighbouring columns can hold
  /// the field above half already 2h above a low column's top: the scan then starts higher, by
  /// h/2 at a time (up to 8h), so that it always interpolates across the crossing (extrapolated
  /// from two values above half, one check of the reference scene put a column 33 cm down).
  double surface(const std::vector<std::vector<Vec3>>& cols, size_t nx, size_t ny, size_t ix, size_t iy,
                 const Vec3& axis, double top) const {
    const double step = 0.125 * o_.bin;
    double z = top + 2.0 * o_.bin, c_above = field(cols, nx, ny, ix, iy, axis, z);
    int steps = 40;  // down to 3h below the top
    for (int k = 0; k < 12 && c_above >= half_; ++k, steps += 4) {
      z += 0.5 * o_.bin;
      c_above = field(cols, nx, ny, ix, iy, axis, z);
    }
    if (c_above >= half_) return z;  // no crossing within 8h above the top: report the scan's top
    for (int k = 0; k < steps; ++k) {
      const double z_below = z - step, c = field(cols, nx, ny, ix, iy, axis, z_below);
      if (c >= half_) return z_below + step * (c - half_) / (c - c_above);
      z = z_below;
      c_above = c;
    }
    return top - 0.5 * o_.bin;
  }

 private:
  const ProfileOptions& o_;
  GaussianKernel kernel_;
  long reach_;
  double half_ = 0.0;
  double volume() const { return o_.rings ? o_.bin * o_.bin : o_.bin * o_.bin * o_.bin; }
  /// sum_j h^D W at (axis.x, axis.y, z) over the columns within the kernel's reach; in rz the
  /// rings' mirror images across the axis count too (the field of the half plane).
  double field(const std::vector<std::vector<Vec3>>& cols, size_t nx, size_t ny, size_t ix, size_t iy,
               const Vec3& axis, double z) const {
    double c = 0.0;
    const long x0 = long(ix) - reach_, x1 = long(ix) + reach_;
    const long y0 = o_.rings ? 0 : long(iy) - reach_, y1 = o_.rings ? 0 : long(iy) + reach_;
    for (long i = x0; i <= x1; ++i)
      for (long j = y0; j <= y1; ++j) {
        if (i < 0 || j < 0 || i >= long(nx) || j >= long(ny)) continue;
        for (const Vec3& x : cols[size_t(i) * ny + size_t(j)]) {
          const double dz = x.z() - z;
          if (o_.rings) {
            const double r = std::abs(x.x());
            c += kernel_.value((r - axis.x()) * (r - axis.x()) + dz * dz);
            c += kernel_.value((r + axis.x()) * (r + axis.x()) + dz * dz);  // the mirror image
          } else {
            // The particle and, across each mirror plane of a half or quarter target, its images.
            for (int mx = 0; mx <= (o_.mirror_x ? 1 : 0); ++mx)
              for (int my = 0; my <= (o_.mirror_y ? 1 : 0); ++my) {
                const double dx = (mx ? -x.x() : x.x()) - axis.x(), dy = (my ? -x.y() : x.y()) - axis.y();
                c += kernel_.value(dx * dx + dy * dy + dz * dz);
              }
          }
        }
      }
    return c * volume();
  }
};

std::vector<SurfaceColumn> surfaceColumns(const Particles& P, const std::vector<int>& neighbours,
                                          const ProfileOptions& o) {
  // Columns are the cells of an h-wide horizontal grid aligned with the initial lattice (its
  // points sit at cell centres); in rz the column of bin b is the rings with r in [b h, (b+1) h).
  const long n = long(std::ceil(o.r_max / o.bin));
  const long nx0 = o.rings ? 0 : -n, ny0 = o.rings ? 0 : -n;
  const size_t nx = size_t(n - nx0), ny = o.rings ? 1 : size_t(n - ny0);
  std::vector<std::vector<Vec3>> col(nx * ny);
  for (size_t i = 0; i < P.size(); ++i) {
    if (!grounded(P, neighbours, o, i)) continue;
    const Vec3& x = P.x[i];
    const long ix = long(std::floor((o.rings ? std::abs(x.x()) : x.x()) / o.bin)) - nx0;
    const long iy = o.rings ? 0 : long(std::floor(x.y() / o.bin)) - ny0;
    if (ix < 0 || iy < 0 || ix >= long(nx) || iy >= long(ny)) continue;
    col[size_t(ix) * ny + size_t(iy)].push_back(x);
  }
  // The columns' tops below any gap (particles in flight): only those particles are the
  // surface's (the colour field's) too.
  std::vector<double> top(nx * ny, std::numeric_limits<double>::quiet_NaN());
  for (size_t c = 0; c < col.size(); ++c) {
    if (col[c].empty()) continue;
    std::vector<double> z;
    for (const Vec3& x : col[c]) z.push_back(x.z());
    top[c] = columnTop(z, o.max_gap);
    col[c].erase(std::remove_if(col[c].begin(), col[c].end(), [&](const Vec3& x) { return x.z() > top[c]; }),
                 col[c].end());
  }
  const std::optional<ColourField> colour = o.support > 0.0 ? std::optional<ColourField>(o) : std::nullopt;
  std::vector<SurfaceColumn> out;
  for (size_t ix = 0; ix < nx; ++ix)
    for (size_t iy = 0; iy < ny; ++iy) {
      const size_t c = ix * ny + iy;
      if (col[c].empty()) continue;
      SurfaceColumn s;
      s.x = (double(long(ix) + nx0) + 0.5) * o.bin;
      s.y = o.rings ? 0.0 : (double(long(iy) + ny0) + 0.5) * o.bin;
      s.top = colour ? colour->surface(col, nx, ny, ix, iy, Vec3(s.x, s.y, 0.0), top[c]) : top[c];
      for (const Vec3& x : col[c]) s.reach = std::max(s.reach, o.rings ? std::abs(x.x()) : std::hypot(x.x(), x.y()));
      out.push_back(s);
    }
  return out;
}

/// The apparent crater of a profile about `level` (CraterMetrics). Bins without a grounded
/// particle inside the cavity (a column of the central jet still in flight) take the height
/// interpolated between their finite neighbours.
void measureApparentCrater(const SurfaceProfile& fin, double level, CraterMetrics& m) {
  const size_t n = fin.z.size();
  std::vector<double> z = fin.z;
  for (size_t b = 0; b < n; ++b) {
    if (std::isfinite(z[b])) continue;
    size_t lo = b, hi = b;
    while (lo > 0 && !std::isfinite(fin.z[lo])) --lo;
    while (hi + 1 < n && !std::isfinite(fin.z[hi])) ++hi;
    const bool l = std::isfinite(fin.z[lo]), u = std::isfinite(fin.z[hi]);
    if (l && u) z[b] = fin.z[lo] + (fin.z[hi] - fin.z[lo]) * double(b - lo) / double(hi - lo);
    else if (l || u) z[b] = l ? fin.z[lo] : fin.z[hi];
  }
  if (n == 0 || !std::isfinite(z[0]) || z[0] >= level) return;
  double volume = 0.0, deepest = 0.0;
  for (size_t b = 0; b < n; ++b) {
    if (!std::isfinite(z[b])) return;
    if (z[b] >= level) {
      // A cavity is deeper than the quarter bin the undisturbed surface settles within (the
      // "interior" of the rim search below); an unstruck target's nanometre dips are none.
      if (deepest <= 0.25 * fin.bin) return;
      // The level crossing between the bin centres b - 1 and b, linear in between.
      const double f = (level - z[b - 1]) / (z[b] - z[b - 1]);
      m.apparent_radius = fin.r[b - 1] + f * (fin.r[b] - fin.r[b - 1]);
      m.apparent_volume = volume;
      m.apparent_found = true;
      return;
    }
    volume += 2.0 * M_PI * fin.r[b] * fin.bin * (level - z[b]);
    deepest = std::max(deepest, level - z[b]);
  }
}

/// A run of bins standing more than two bin widths above the bins on both sides of it (or above
/// the one side it has) is steeper than 63 degrees at both edges; when it is also taller than it
/// is wide, no resting sand heap is (the angle of repose is about 35 degrees): it is a column
/// still in flight or falling back (the central jet), not the surface. One such bin was the only
/// case caught before; the 1000 m/s quartz run in rz ends with a jet two bins (0.52 cm) wide
/// standing 11 cm above its 7 cm deep floor, which the rim search took for the rim at 0.8 cm.
/// The runs are judged on the unfiltered profile and set to NaN (no surface there).
void removeStandingColumns(std::vector<double>& zs, double bin) {
  const std::vector<double> z = zs;
  const size_t nb = z.size();
  constexpr size_t kWidestColumn = 32;  // bins; a column wider than 32 h is no jet
  for (size_t i = 0; i < nb; ++i) {
    if (!std::isfinite(z[i])) continue;
    const bool has_lo = i > 0 && std::isfinite(z[i - 1]);
    double lowest = std::numeric_limits<double>::infinity();
    for (size_t j = i; j < nb && j < i + kWidestColumn && std::isfinite(z[j]); ++j) {
      lowest = std::min(lowest, z[j]);
      if (has_lo && lowest - z[i - 1] <= 2.0 * bin) break;  // a wider run only lowers `lowest`
      const bool has_hi = j + 1 < nb && std::isfinite(z[j + 1]);
      if (!has_lo && !has_hi) continue;
      const double flank = std::max(has_lo ? z[i - 1] : -std::numeric_limits<double>::infinity(),
                                    has_hi ? z[j + 1] : -std::numeric_limits<double>::infinity());
      const double height = lowest - flank, width = double(j - i + 1) * bin;
      if (height > 2.0 * bin && height > width) {
        for (size_t k = i; k <= j; ++k) zs[k] = std::numeric_limits<double>::quiet_NaN();
        break;
      }
    }
  }
}

/// The rim crest of a profile (docs/model.md 6: the highest point of the rim): going outward
/// from the crater's interior (below the pre-impact level), the first maximum above the level
/// whose outer flank then falls by at least half its height above the level. A higher bump
/// further out is landed ejecta, not the rim (the reference rz run has a 5.0 mm ejecta ring at
/// 7.1 cm beyond a 3.6 mm rim at 4.5 cm, with the surface between falling to 0.5 mm). Without
/// such a maximum (no crater yet, or a crater that fills the target) the highest point before
/// `end`. "Interior" means below the level by more than a quarter bin: the undisturbed surface
/// sits within ~0.15 h of it. Returns z.size() when the profile has no finite bin.
size_t crestIndex(const std::vector<double>& z, double level, double bin, size_t end) {
  const size_t n = z.size();
  end = std::min(end, n);
  size_t best = n;
  double top = -std::numeric_limits<double>::infinity();
  bool inside = false, accepted = false;
  for (size_t b = 1; b < end && !accepted; ++b) {
    if (!std::isfinite(z[b])) continue;
    if (!inside) {
      inside = z[b] < level - 0.25 * bin;
      continue;
    }
    if (z[b] > top) {
      top = z[b];
      best = b;
    } else if (top > level && z[b] < top - 0.5 * (top - level)) {
      accepted = true;
    }
  }
  if (accepted) return best;
  best = n;
  top = -std::numeric_limits<double>::infinity();
  for (size_t b = 1; b < end; ++b)
    if (std::isfinite(z[b]) && z[b] > top) { top = z[b]; best = b; }
  return best;
}

/// The rim crest of a crater with an apparent cavity lies within kRimReach apparent radii of
/// the axis: for simple craters in sand the rim-to-rim diameter is about 1.2-1.35 times the
/// apparent one (the reference rz scene: 1.2-1.35, the published runs' rims over our apparent
/// radii 1.2-1.4). Beyond it the surface carries landed ejecta: in rz, rings that land
/// together form ridges one or two bins wide standing up to twice as high as the rim (the
/// reference scene's members end with them at 6.3-8 cm beside a 0.3-0.8 cm rim at 5-5.7 cm),
/// which the first-maximum rule below took for the rim whenever the rim's own outer flank fell
/// by less than half its height.
constexpr double kRimReach = 1.6;

/// The highest finite bin with r in [r_lo, r_hi] before `end` (z.size() when none).
size_t highestWithin(const std::vector<double>& z, const std::vector<double>& r, double r_lo, double r_hi, size_t end) {
  size_t best = z.size();
  for (size_t b = 0; b < std::min(end, z.size()); ++b)
    if (r[b] >= r_lo && r[b] <= r_hi && std::isfinite(z[b]) && (best == z.size() || z[b] > z[best])) best = b;
  return best;
}

/// Sub-bin offset of a local maximum from the parabola through it and its two neighbours;
/// 0 unless bin b is a true local maximum (the vertex then lies within half a bin).
double vertexOffset(const std::vector<double>& z, size_t b, double bin) {
  if (b == 0 || b + 1 >= z.size() || !std::isfinite(z[b - 1]) || !std::isfinite(z[b + 1])) return 0.0;
  const double a = z[b - 1], c = z[b], e = z[b + 1];
  const double den = a - 2 * c + e;
  if (!(den < 0 && a <= c && e <= c)) return 0.0;
  return std::clamp(0.5 * bin * (a - e) / den, -0.5 * bin, 0.5 * bin);
}

/// The profile smoothed by a Gaussian of width sigma over its finite bins (NaN where no finite
/// bin lies within 2 sigma), mirrored about the axis.
std::vector<double> smoothedProfile(const SurfaceProfile& p, double sigma) {
  const size_t n = p.z.size();
  std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
  const long reach = long(std::ceil(2.0 * sigma / p.bin));
  for (size_t b = 0; b < n; ++b) {
    double sw = 0.0, sz = 0.0;
    for (long k = long(b) - reach; k <= long(b) + reach; ++k) {
      const long j = k < 0 ? -k - 1 : k;  // bin -1 is bin 0's mirror image
      if (j >= long(n) || !std::isfinite(p.z[size_t(j)])) continue;
      const double d = (double(k) - double(b)) * p.bin / sigma;
      const double w = std::exp(-0.5 * d * d);
      sw += w;
      sz += w * p.z[size_t(j)];
    }
    if (sw > 0.0) out[b] = sz / sw;
  }
  return out;
}

/// A crest (maximum) or floor (minimum) located on the raw profile near bin `at`.
struct Extremum {
  double r = 0.0, z = 0.0, se_r = 0.0, se_z = 0.0;
  bool located = false;  ///< the parabola's curvature is resolved and its vertex in the window
};

/// Least-squares parabola z = c0 + c1 u + c2 u^2 (u = r - r_c) through the finite raw bins
/// within `window` of r_c (mirrored about the axis), with the covariance of (c0, c1, c2) from
/// the residuals. Returns false with fewer than 5 points.
struct Parabola {
  double c[3] = {0, 0, 0};
  double cov[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
};
bool fitParabola(const SurfaceProfile& p, double r_c, double window, Parabola& f) {
  std::vector<double> us, zs;
  for (size_t b = 0; b < p.z.size(); ++b) {
    if (!std::isfinite(p.z[b])) continue;
    for (double r : {p.r[b], -p.r[b]})
      if (std::abs(r - r_c) <= window * (1.0 + 1e-9)) {
        us.push_back(r - r_c);
        zs.push_back(p.z[b]);
      }
  }
  const size_t m = us.size();
  if (m < 5) return false;
  double A[3][3] = {{0}}, y[3] = {0};
  for (size_t i = 0; i < m; ++i) {
    const double row[3] = {1.0, us[i], us[i] * us[i]};
    for (int a = 0; a < 3; ++a) {
      y[a] += row[a] * zs[i];
      for (int b = 0; b < 3; ++b) A[a][b] += row[a] * row[b];
    }
  }
  // Inverse of the 3x3 normal matrix by cofactors.
  double inv[3][3];
  const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                     A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  if (!(std::abs(det) > 0.0)) return false;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const int a1 = (b + 1) % 3, a2 = (b + 2) % 3, b1 = (a + 1) % 3, b2 = (a + 2) % 3;
      inv[a][b] = (A[a1][b1] * A[a2][b2] - A[a1][b2] * A[a2][b1]) / det;
    }
  for (int a = 0; a < 3; ++a) f.c[a] = inv[a][0] * y[0] + inv[a][1] * y[1] + inv[a][2] * y[2];
  double rss = 0.0;
  for (size_t i = 0; i < m; ++i) {
    const double e = zs[i] - (f.c[0] + f.c[1] * us[i] + f.c[2] * us[i] * us[i]);
    rss += e * e;
  }
  const double s2 = rss / double(m - 3);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) f.cov[a][b] = s2 * inv[a][b];
  return true;
}

/// Locate the extremum of the raw profile near bin `at` of the smoothed profile `zs`: a
/// parabola through the window about it, re-centred on its vertex while the vertex moves by
/// more than a bin (at most 4 times). Where the curvature is not resolved, the smoothed
/// profile's own extremum, refined within its bin, with the window's spread as its error.
Extremum locateExtremum(const SurfaceProfile& p, const std::vector<double>& zs, size_t at, double window, bool maximum) {
  Extremum e;
  const double sign = maximum ? 1.0 : -1.0;
  double centre = p.r[at];
  std::vector<double> neg(zs.size());
  for (size_t b = 0; b < zs.size(); ++b) neg[b] = sign * zs[b];
  e.r = centre + vertexOffset(neg, at, p.bin);
  e.z = zs[at];
  e.se_r = window / std::sqrt(3.0);  // uniform over the window
  e.se_z = 0.0;
  for (int iter = 0; iter < 4; ++iter) {
    // A window that holds too few bins (a jet hiding the floor's) widens to twice its width.
    Parabola f;
    bool fitted = false;
    for (double widen : {1.0, 1.5, 2.0})
      if ((fitted = fitParabola(p, centre, widen * window, f))) break;
    if (!fitted) return e;
    const double c1 = f.c[1], c2 = f.c[2];
    const double se_c2 = std::sqrt(std::max(f.cov[2][2], 0.0));
    if (!(sign * c2 < -2.0 * se_c2) || c2 == 0.0) return e;  // too flat (or the wrong way) to locate
    const double u = -c1 / (2.0 * c2);
    if (std::abs(u) > window) return e;                       // the vertex is outside: no extremum here
    if (std::abs(u) > p.bin && iter < 3 && centre + u > 0.0) {
      centre += u;  // re-centre and fit again
      continue;
    }
    // Vertex and its error propagated from the coefficients' covariance: du/dc1 = -1/(2 c2),
    // du/dc2 = c1/(2 c2^2); the height z0 = c0 + c1 u + c2 u^2 has dz0/dc = (1, u, u^2) at the vertex.
    const double g1 = -1.0 / (2.0 * c2), g2 = c1 / (2.0 * c2 * c2);
    const double var_u = g1 * g1 * f.cov[1][1] + 2 * g1 * g2 * f.cov[1][2] + g2 * g2 * f.cov[2][2];
    const double gz[3] = {1.0, u, u * u};
    double var_z = 0.0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) var_z += gz[a] * gz[b] * f.cov[a][b];
    e.r = std::abs(centre + u);  // a floor vertex just across the axis is the axis's mirror image
    e.z = f.c[0] + c1 * u + c2 * u * u;
    e.se_r = std::sqrt(std::max(var_u, 0.0));
    e.se_z = std::sqrt(std::max(var_z, 0.0));
    e.located = true;
    return e;
  }
  return e;
}

}  // namespace

SurfaceProfile surfaceProfile(const Particles& P, const std::vector<int>& neighbours, const ProfileOptions& o) {
  SurfaceProfile prof;
  prof.bin = o.bin;
  const size_t nb = size_t(std::ceil(o.r_max / o.bin));
  // The surface of a radial bin is the median of the tops of the columns whose centres lie in it
  // (docs/model.md 6: z_s(r), the profile of a typical cut through the crater). In rz a bin is one
  // column of rings, already the azimuthal average. In 3d a bin at radius r holds ~2 pi r / h
  // columns (a quarter of that in a quarter target); their highest top is an extreme-value
  // statistic that rises with the number of columns, so with r and with resolution: on the
  // quartz 100 m/s scene at h = 0.5 cm it put a 1.03 cm "rim" 5.7 cm out where the median cut
  // has 0.36 cm at 4.8 cm (docs/validation.md). The median is mirror-invariant, so a quarter
  // target and the full one give the same profile.
  std::vector<std::vector<double>> tops(nb);
  prof.reach.assign(nb, 0.0);
  for (const SurfaceColumn& c : surfaceColumns(P, neighbours, o)) {
    const size_t b = size_t(std::hypot(c.x, c.y) / o.bin);
    if (b >= nb) continue;
    tops[b].push_back(c.top);
    prof.reach[b] = std::max(prof.reach[b], c.reach);
  }
  prof.r.resize(nb);
  prof.z.assign(nb, std::numeric_limits<double>::quiet_NaN());
  for (size_t b = 0; b < nb; ++b) {
    prof.r[b] = (double(b) + 0.5) * o.bin;
    auto& t = tops[b];
    if (t.empty()) continue;
    std::sort(t.begin(), t.end());
    const size_t m = t.size() / 2;
    prof.z[b] = t.size() % 2 ? t[m] : 0.5 * (t[m - 1] + t[m]);
  }
  removeStandingColumns(prof.z, o.bin);
  return prof;
}

CraterPlanform measurePlanform(const Particles& P, const std::vector<int>& neighbours, const ProfileOptions& o,
                               double level, bool mirror_x, bool mirror_y) {
  CraterPlanform pf;
  double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
  for (const SurfaceColumn& c : surfaceColumns(P, neighbours, o)) {
    if (std::hypot(c.x, c.y) > 0.9 * o.r_max) continue;  // away from the container wall
    if (c.top >= level - 0.5 * o.bin) continue;
    ++pf.cells;
    xmin = std::min(xmin, c.x); xmax = std::max(xmax, c.x);
    ymin = std::min(ymin, c.y); ymax = std::max(ymax, c.y);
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
  measureApparentCrater(fin, level, m);
  const size_t end = size_t(0.9 * double(n));  // away from the container wall
  // The measure of single bins, kept beside the fitted one.
  const size_t best_bin = crestIndex(fin.z, level, fin.bin, end);
  if (best_bin < n) {
    m.rim_radius_bin = fin.r[best_bin] + vertexOffset(fin.z, best_bin, fin.bin);
    double lowest = std::numeric_limits<double>::infinity();
    for (size_t b = 0; b <= best_bin; ++b)
      if (std::isfinite(fin.z[b])) lowest = std::min(lowest, fin.z[b]);
    m.depth_bin = fin.z[best_bin] - lowest;
  }
  // The fitted measure: the crest is chosen on a smoothed surface (bumps narrower than the
  // window are no crests), then located by a parabola through the raw bins within the window.
  // The window scales with the crater (a fifth of its apparent radius), so that it holds the
  // same part of the rim at every resolution, and is at least 2 h (5 bins).
  m.fit_window = std::max(2.0 * fin.bin, m.apparent_found ? 0.2 * m.apparent_radius : 0.0);
  const std::vector<double> zs = smoothedProfile(fin, 0.5 * m.fit_window);
  const size_t crest = m.apparent_found ? highestWithin(zs, fin.r, m.apparent_radius, kRimReach * m.apparent_radius, end)
                                         : crestIndex(zs, level, fin.bin, end);
  if (crest >= n) return m;
  const Extremum top = locateExtremum(fin, zs, crest, m.fit_window, /*maximum=*/true);
  // The floor: the smoothed surface's lowest point inside the crest, fitted the same way (the
  // profile is mirrored about the axis, so a pit on it is a minimum, not an edge).
  size_t low = n;
  for (size_t b = 0; b <= crest; ++b)
    if (std::isfinite(zs[b]) && (low == n || zs[b] < zs[low])) low = b;
  const Extremum floor = locateExtremum(fin, zs, low, m.fit_window, /*maximum=*/false);
  m.rim_radius = top.r;
  m.rim_radius_se = top.se_r;
  m.rim_located = top.located;
  m.rim_height = top.z - level;
  m.floor_z = floor.z - level;
  m.depth = top.z - floor.z;
  m.depth_se = std::hypot(top.se_z, floor.se_z);
  // A rim stands above the lattice's round-off: an unstruck target settles into bumps of
  // nanometres, and its highest one is no rim. 1% of a bin (50 um at h = 0.5 cm) is far below
  // any crater's rim (the recorded runs end with rims of 0.48-2 h) and far above settling.
  m.found = m.rim_height > 0.01 * fin.bin;
  return m;
}

}  // namespace crater
