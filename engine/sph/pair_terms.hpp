#pragma once
/// @file pair_terms.hpp
/// @brief The terms of one particle-neighbour pair of the balance laws (docs/model.md 1), as
/// small pure functions on Lanes (kLanes neighbours at once, lanes.hpp), and the lane-wise
/// sums they add to. The pair loop (rates.cpp) collects a particle's neighbours inside the
/// cut-off (NeighbourSet) and runs these over kLanes neighbours at a time: lane l sums the
/// neighbours l, l + kLanes, ..., and the lanes are added in a fixed order at the end, so a
/// particle's sums depend on its neighbour list only, never on the thread count.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <vector>

#include "sph/gaussian_exp.hpp"
#include "sph/lanes.hpp"
#include "sph/rates.hpp"

namespace crater {

/// Constants of one evaluation's pair loop.
struct PairConstants {
  double h, h2, rc2, norm, inv_h2, alpha, beta, axis_r;
  /// Variable h (docs/model.md 1c): the pair's h_ab = (h_a + h_b) / 2 sets the kernel; its
  /// cut-off is then rc2 h_ab^2 and its normalisation norm1 / h_ab^dim.
  double norm1 = 0.0;
};

/// The pair's smoothing length h_ab = (h_a + h_b) / 2 (docs/model.md 1c): one kernel for both
/// directions of the pair, so its gradient is antisymmetric and momentum is conserved.
inline Lanes pairH(double h_a, Lanes h_b) { return 0.5 * (h_a + h_b); }

/// The sums over one particle's neighbours (docs/model.md 1).
struct PairSums {
  double A[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  ///< sum V_j (v_j - v_i) (x) gradW
  double B[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  ///< sum m_j (v_j - v_i) (x) gradW
  double M[6] = {0, 0, 0, 0, 0, 0};                   ///< sum V_j gradW (x) (x_j - x_i): xx yy zz xy xz yz
  double ax = 0, ay = 0, az = 0, du = 0, du_visc = 0, mu_max = 0, gr = 0;
  double cs_max = 0;  ///< the fastest signal speed among the neighbours
  /// The length of the Courant step (stableStep): 0 for the particle's own h; a fixed particle
  /// of a variable-h target takes its pairs' with moving neighbours (RateEvaluator::wallStepH).
  double step_h = 0;
  int count = 0;
};

/// PairSums, one partial sum per lane.
struct LaneSums {
  Lanes A[9] = {}, B[9] = {}, M[6] = {};
  Lanes ax = {}, ay = {}, az = {}, du = {}, du_visc = {}, mu_max = {}, gr = {}, cs_max = {};

  /// The lanes added in a fixed order (sumLanes).
  PairSums total(int count) const {
    PairSums s;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        s.A[a][b] = sumLanes(A[3 * a + b]);
        s.B[a][b] = sumLanes(B[3 * a + b]);
      }
    for (int a = 0; a < 6; ++a) s.M[a] = sumLanes(M[a]);
    s.ax = sumLanes(ax); s.ay = sumLanes(ay); s.az = sumLanes(az);
    s.du = sumLanes(du); s.du_visc = sumLanes(du_visc); s.gr = sumLanes(gr);
    s.mu_max = maxOfLanes(mu_max);
    s.cs_max = maxOfLanes(cs_max);
    s.count = count;
    return s;
  }
};

/// Field f of the kLanes records p[0 .. kLanes).
inline Lanes field(const NeighbourData* const* p, double NeighbourData::*f) {
  return Lanes{p[0]->*f, p[1]->*f, p[2]->*f, p[3]->*f};
}
inline Lanes stressField(const NeighbourData* const* p, int c) {
  return Lanes{p[0]->T[c], p[1]->T[c], p[2]->T[c], p[3]->T[c]};
}

/// a . b of two lane vectors of 3-vectors. RZ: the rings lie in the r-z half-plane y = 0 with
/// no theta velocity, so every y component (dy, gy, dvy) is exactly 0 and its term is left out:
/// (a_x b_x + 0) + a_z b_z is a_x b_x + a_z b_z to the bit (up to the sign of a zero result).
template <bool RZ>
inline Lanes dot3(Lanes ax, Lanes ay, Lanes az, Lanes bx, Lanes by, Lanes bz) {
  if constexpr (RZ) return ax * bx + az * bz;
  else return ax * bx + ay * by + az * bz;
}

/// One particle's neighbours inside the cut-off, in list order, as pointers to their packed
/// records, padded to a multiple of kLanes with a massless copy of the particle itself (zero
/// mass, volume and signal speed, its own position and velocity), which adds exactly 0 to
/// every sum. The lanes read the records through the pointers: copying the records into
/// columns first cost as much as the arithmetic (measured: 25% of a 3d run against 35%).
class NeighbourSet {
 public:
  /// The candidates list[0 .. count) of particle a in packed that lie within the cut-off
  /// (r^2 < rc2, the truncated kernel of docs/model.md 1).
  /// With VarH the cut-off is the pair's, rc2 h_ab^2 (rc2 then in units of h^2).
  /// RZ: every y is 0 (dot3).
  template <bool RZ, bool VarH = false>
  void gather(const NeighbourData& a, const std::vector<NeighbourData>& packed, const uint32_t* list, size_t count,
              double rc2) {
    ptr_.resize(count + kLanes);
    size_t n = 0;
    for (size_t q = 0; q < count; ++q) {
      const NeighbourData* b = &packed[list[q]];
      const double dx = a.x - b->x, dy = a.y - b->y, dz = a.z - b->z;
      ptr_[n] = b;
      const double hab = VarH ? 0.5 * (a.h + b->h) : 1.0;
      const double r2 = RZ ? dx * dx + dz * dz : dx * dx + dy * dy + dz * dz;
      n += r2 < rc2 * hab * hab;  // branch-free: kept when inside
    }
    size_ = n;
    pad_ = a;
    pad_.m = pad_.V = pad_.cs = 0.0;
    for (; n < padded(); ++n) ptr_[n] = &pad_;
  }
  /// W / norm = exp(-r^2 / h^2) of every neighbour, into kernel(): a pass of its own, whose
  /// chunks are independent, so that the series of gaussianExp overlaps across neighbours
  /// instead of stalling the pair terms behind it.
  /// With VarH, inv_h2 is ignored: each pair's is 1 / h_ab^2.
  template <bool RZ, bool VarH = false>
  void computeKernel(const NeighbourData& a, double inv_h2) {
    w_.resize(padded());
    if (VarH) ih2_.resize(padded());
    for (size_t q0 = 0; q0 < padded(); q0 += kLanes) {
      const NeighbourData* const* b = at(q0);
      const Lanes dx = a.x - field(b, &NeighbourData::x), dy = a.y - field(b, &NeighbourData::y),
                  dz = a.z - field(b, &NeighbourData::z);
      Lanes ih2 = broadcast(inv_h2);
      if constexpr (VarH) {
        const Lanes hab = pairH(a.h, field(b, &NeighbourData::h));
        ih2 = 1.0 / (hab * hab);
        std::memcpy(ih2_.data() + q0, &ih2, sizeof ih2);
      }
      const Lanes e = gaussianExp(-dot3<RZ>(dx, dy, dz, dx, dy, dz) * ih2);
      std::memcpy(w_.data() + q0, &e, sizeof e);
    }
  }
  /// 1 / h_ab^2 of neighbours q0 .. q0 + kLanes - 1 (computeKernel with VarH first): the pair
  /// terms reuse the kernel pass's division.
  Lanes invH2(size_t q0) const { return loadLanes(ih2_.data() + q0); }
  /// exp(-r^2 / h^2) of neighbours q0 .. q0 + kLanes - 1 (computeKernel first).
  Lanes kernel(size_t q0) const { return loadLanes(w_.data() + q0); }
  /// Neighbours inside the cut-off; padded(): rounded up to whole lanes.
  size_t size() const { return size_; }
  size_t padded() const { return (size_ + kLanes - 1) / kLanes * kLanes; }
  /// The records of neighbours q0 .. q0 + kLanes - 1.
  const NeighbourData* const* at(size_t q0) const { return ptr_.data() + q0; }

 private:
  std::vector<const NeighbourData*> ptr_;
  std::vector<double> w_, ih2_;
  NeighbourData pad_;
  size_t size_ = 0;
};

/// The pair's separation and kernel gradient, grad_i W = F (x_i - x_j), and relative velocity.
struct PairGeometry {
  Lanes dx, dy, dz, r2, F, gx, gy, gz, dvx, dvy, dvz;
};

/// Continuity, the velocity gradient and the kernel-correction moments (docs/model.md 1): the
/// neighbour's volume Vj and mass mB as the geometry weights them. RZ: the sums of a y (theta)
/// component, exactly 0 for every pair (dot3), are not formed; they stay 0.
template <bool RZ>
inline void addGradients(const PairGeometry& g, Lanes Vj, Lanes mB, LaneSums& s) {
  s.A[0] += Vj * g.dvx * g.gx; s.A[2] += Vj * g.dvx * g.gz;
  s.A[6] += Vj * g.dvz * g.gx; s.A[8] += Vj * g.dvz * g.gz;
  s.B[0] += mB * g.dvx * g.gx; s.B[2] += mB * g.dvx * g.gz;
  s.B[6] += mB * g.dvz * g.gx; s.B[8] += mB * g.dvz * g.gz;
  const Lanes VF = -Vj * g.F;  // gradW (x) (x_j - x_i) = -F dx (x) dx
  s.M[0] += VF * g.dx * g.dx; s.M[2] += VF * g.dz * g.dz; s.M[4] += VF * g.dx * g.dz;
  if constexpr (!RZ) {
    s.A[1] += Vj * g.dvx * g.gy; s.A[3] += Vj * g.dvy * g.gx; s.A[4] += Vj * g.dvy * g.gy;
    s.A[5] += Vj * g.dvy * g.gz; s.A[7] += Vj * g.dvz * g.gy;
    s.B[1] += mB * g.dvx * g.gy; s.B[3] += mB * g.dvy * g.gx; s.B[4] += mB * g.dvy * g.gy;
    s.B[5] += mB * g.dvy * g.gz; s.B[7] += mB * g.dvz * g.gy;
    s.M[1] += VF * g.dy * g.dy; s.M[3] += VF * g.dx * g.dy; s.M[5] += VF * g.dy * g.dz;
  }
}

/// Monaghan viscosity Pi (docs/model.md 1), approaching pairs only, (v_i - v_j).(x_i - x_j) < 0;
/// 0 for the others. c_a, c_b: bulk sound speeds; rho_a, rho_b: densities; f_a, f_b: the
/// viscosity factors alpha_i / alpha (docs/model.md 1b), whose pair mean scales alpha and beta
/// alike (1 with the published scheme, where the product is exact and the sums unchanged).
/// hab, hab2: the pair's smoothing length and its square (k.h, k.h2 on a uniform lattice).
template <bool RZ>
inline Lanes viscosity(const PairConstants& k, const PairGeometry& g, Lanes hab, Lanes hab2, double c_a, Lanes c_b,
                       double rho_a, Lanes rho_b, double f_a, Lanes f_b, LaneSums& s) {
  const Lanes vr = -dot3<RZ>(g.dvx, g.dvy, g.dvz, g.dx, g.dy, g.dz);
  const Lanes zero = {};
  const auto approaching = vr < 0.0;
  const Lanes mu = hab * vr / (g.r2 + 0.01 * hab2);
  s.mu_max = maxLanes(s.mu_max, approaching ? -mu : zero);
  const Lanes Pi = (-k.alpha * mu * 0.5 * (c_a + c_b) + k.beta * mu * mu) / (0.5 * (rho_a + rho_b));
  return approaching ? Pi * (0.5 * (f_a + f_b)) : zero;
}

/// 3d momentum, m_j [sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi I] . grad_i W, and energy (its
/// pressure and viscosity part). t: T_i + T_j (xx yy zz xy xz yz); vg: (v_j - v_i) . grad_i W;
/// pr: p_i / rho_i^2 + p_j / rho_j^2.
inline void addMomentum3d(const PairGeometry& g, Lanes mj, const Lanes t[6], Lanes pr, Lanes Pi, Lanes vg,
                          LaneSums& s) {
  s.ax += mj * ((t[0] - Pi) * g.gx + t[3] * g.gy + t[4] * g.gz);
  s.ay += mj * (t[3] * g.gx + (t[1] - Pi) * g.gy + t[5] * g.gz);
  s.az += mj * (t[4] * g.gx + t[5] * g.gy + (t[2] - Pi) * g.gz);
  s.du -= 0.5 * mj * (pr + Pi) * vg;
  s.du_visc -= 0.5 * mj * Pi * vg;
}

/// r-z momentum and energy (Brookshaw; Garcia-Senz et al. 2009): with the mass per radian
/// m_j r_j and the planar density eta = rho r, (1/eta) div(r sigma) = sum_j m_j r_j (T_i + T_j) .
/// grad W, T = sigma / (rho^2 r). The (sigma_rr) / r and sigma_rz / r hoop terms are inside this
/// sum; only -sigma_tt / (rho r) is left for the particle (RateEvaluator::finishParticle).
///
/// Viscosity. Pi is a pair pressure (Pi ~ q / rho^2) and, like p, isotropic: its hoop component
/// q_tt = q_rr cancels the q_rr / r of div(r sigma), so in r it exerts only -grad q / rho, the
/// planar sum m_j Pi d_r W (the area-weighted form of Petschek & Libersky 1993). In z it is the
/// r-weighted m_j r_j Pi (1/r_i + 1/r_j) / 2 d_z W, whose pair forces between two rings are
/// equal and opposite, so axial momentum is conserved to round-off (radial momentum is not a
/// conserved quantity in r-z). Weighting the r part by r as well, as before, left a spurious
/// inward force of order q / (2 rho r) on every compressed ring, largest next to the axis: it
/// held the projectile back, and the rz crater at h = r_p was 32% smaller than the 3d quarter's
/// (docs/validation.md). rj, wj = r_j / r_i: the neighbour's regularised radius and weight;
/// inv_rj: 1 / r_j (NeighbourData::ir); pr_i, pr_j: p / rho^2 of the particle and the neighbour;
/// vxi, vxj: the radial velocities.
inline void addMomentumRZ(const PairGeometry& g, Lanes mj, const Lanes t[6], Lanes pr_i, Lanes pr_j, Lanes Pi,
                          Lanes vg, double inv_ri, double ri, Lanes rj, Lanes inv_rj, Lanes wj, double vxi, Lanes vxj,
                          LaneSums& s) {
  const Lanes mr = mj * rj, Pz = 0.5 * Pi * (inv_ri + inv_rj);
  s.gr += mr * g.gx;  // sum_j m_j r_j d_r W: the discrete grad(eta) of the hoop balance
  s.ax += mr * (t[0] * g.gx + t[4] * g.gz) - mj * Pi * g.gx;  // T_xy gy = 0 (dot3)
  // No theta row: T_xy = T_yz = 0 and gy = 0 in r-z (the theta balance is the hoop term), so
  // s.ay stays 0.
  s.az += mr * (t[4] * g.gx + (t[2] - Pz) * g.gz);  // T_yz gy = 0
  // Pressure part: the pairwise counterpart of the momentum sum, m_j r_j (p_i / (rho_i^2 r_i) +
  // p_j / (rho_j^2 r_j)) = m_j (w_j p_i / rho_i^2 + p_j / rho_j^2).
  s.du -= 0.5 * mj * (wj * pr_i + pr_j) * vg;
  // Viscous heating: half of minus the power of the pair's viscous forces above (planar in r,
  // r-weighted in z) per unit ring mass of i, so that the semi-discrete budget closes. It
  // includes the work of the viscous pressure on the hoop strain (the r_i v_r,i - r_j v_r,j),
  // and reduces to the 3d m_j Pi (v_i - v_j) . grad W / 2 for r_i = r_j. (0 when Pi = 0.)
  const Lanes q = 0.5 * mj * Pi * inv_ri * (g.gx * (ri * vxi - rj * vxj) + 0.5 * (ri + rj) * g.gz * -g.dvz);
  s.du += q;
  s.du_visc += q;
}

/// The kLanes neighbours q0 .. q0 + kLanes - 1 of particle a (inv_ri, ri: the regularised
/// radius of a in rz), added to the sums: continuity and the velocity gradient, momentum and
/// energy, Monaghan viscosity. RZ is the geometry, a compile-time policy: in 3d the ring
/// weights are 1 and drop out exactly.
template <bool RZ, bool VarH = false, bool Tensionless = false>
inline void addPairs(const NeighbourData& a, const NeighbourSet& nb, size_t q0, const PairConstants& k,
                     double inv_ri, double ri, LaneSums& s) {
  const NeighbourData* const* b = nb.at(q0);
  const Lanes bx = field(b, &NeighbourData::x), bm = field(b, &NeighbourData::m), bV = field(b, &NeighbourData::V);
  PairGeometry g;
  g.dx = a.x - bx; g.dy = a.y - field(b, &NeighbourData::y); g.dz = a.z - field(b, &NeighbourData::z);
  g.r2 = dot3<RZ>(g.dx, g.dy, g.dz, g.dx, g.dy, g.dz);
  s.cs_max = maxLanes(s.cs_max, field(b, &NeighbourData::cs));
  Lanes hab = broadcast(k.h), hab2 = broadcast(k.h2), norm = broadcast(k.norm), ih2 = broadcast(k.inv_h2);
  if constexpr (VarH) {
    // docs/model.md 1c: W(r, h_ab), its normalisation (1 / (h_ab sqrt(pi)))^dim.
    hab = pairH(a.h, field(b, &NeighbourData::h));
    hab2 = hab * hab;
    ih2 = nb.invH2(q0);  // 1 / hab2, from the kernel pass
    if constexpr (RZ) norm = k.norm1 * ih2;  // rz is 2d (SolverConfig::dim)
    else norm = k.norm1 * ih2 * (1.0 / hab);
  }
  const Lanes W = norm * nb.kernel(q0);
  g.F = -2.0 * ih2 * W;
  g.gx = g.F * g.dx; g.gy = g.F * g.dy; g.gz = g.F * g.dz;
  const Lanes bvx = field(b, &NeighbourData::vx);
  g.dvx = bvx - a.vx; g.dvy = field(b, &NeighbourData::vy) - a.vy; g.dvz = field(b, &NeighbourData::vz) - a.vz;
  const Lanes vg = dot3<RZ>(g.dvx, g.dvy, g.dvz, g.gx, g.gy, g.gz);
  // r-z: the velocity gradient that is the exact counterpart of the r-weighted momentum sum
  // below weights each neighbour by r_j / r_i, (1/eta_i) sum_j m_j r_j (...) with eta = rho r.
  // With the plain planar weights the strain rate near the axis (r_j / r_i up to 3 between the
  // first two rings) was not conjugate to the force, and a smooth shear mode of the axis rings
  // grew by e every ~20 h / V_p whatever the time step (measured on the P-wave column).
  const Lanes rj = RZ ? maxLanes(absLanes(bx), broadcast(k.axis_r)) : broadcast(1.0);  // regularised |r_j|
  const Lanes wj = rj * inv_ri;
  Lanes t[6];
  for (int c = 0; c < 6; ++c) t[c] = a.T[c] + stressField(b, c);
  Lanes pr_i = broadcast(a.pr), pr_j = field(b, &NeighbourData::pr), mS = RZ ? bm * wj : bm;
  if constexpr (Tensionless) {
    // docs/model.md 1d: a pair across the projectile's face whose summed stress is tensile along
    // the pair line (e.(T_i + T_j).e > 0: the pair force would pull the two together) is an
    // open contact: no stress force, and none of its work (the pressure part of du and the
    // deviatoric B sum). The test is symmetric in i and j, so the pair stays equal and opposite.
    const Lanes zero = {};
    const Lanes pull = t[0] * g.dx * g.dx + t[1] * g.dy * g.dy + t[2] * g.dz * g.dz +
                       2.0 * (t[3] * g.dx * g.dy + t[4] * g.dx * g.dz + t[5] * g.dy * g.dz);
    const auto open = (field(b, &NeighbourData::body) != a.body) & (pull > 0.0);
    for (Lanes& tc : t) tc = open ? zero : tc;
    pr_i = open ? zero : pr_i;
    pr_j = open ? zero : pr_j;
    mS = open ? zero : mS;
  }
  addGradients<RZ>(g, RZ ? bV * wj : bV, mS, s);
  const Lanes Pi = viscosity<RZ>(k, g, hab, hab2, a.c, field(b, &NeighbourData::c), a.rho, field(b, &NeighbourData::rho), a.vf,
                             field(b, &NeighbourData::vf), s);
  if constexpr (RZ)
    addMomentumRZ(g, bm, t, pr_i, pr_j, Pi, vg, inv_ri, ri, rj, field(b, &NeighbourData::ir), wj, a.vx, bvx, s);
  else addMomentum3d(g, bm, t, pr_i + pr_j, Pi, vg, s);
}

}  // namespace crater
