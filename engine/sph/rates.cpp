#include "sph/rates.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace crater {

RateEvaluator::RateEvaluator(SolverConfig cfg, std::vector<Material> materials)
    : cfg_(std::move(cfg)), materials_(std::move(materials)), kernel_(cfg_.h, cfg_.support, cfg_.dim()) {}

double RateEvaluator::sphMass(const Particles& P, size_t i) const {
  if (cfg_.geometry == Geometry::RZ) return P.mass[i] / (2.0 * M_PI * std::max(P.x[i].x(), cfg_.axisRadius()));
  return P.mass[i];
}

void RateEvaluator::computeEos(const Particles& P, EosState& eos, const std::vector<uint8_t>* needed) const {
  const size_t n = P.size();
  eos.p.resize(n);
  eos.c.resize(n);
  eos.c_signal.resize(n);
  eos.G.resize(n);
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    if (needed && !(*needed)[i]) continue;
    const Material& m = materials_[P.material[i]];
    if (m.kind == MaterialKind::Granular) {
      const double p = m.granular.pressure(P.rho[i]);
      const double K = m.granular.bulk_modulus(p, P.rho[i]);
      eos.p[i] = p;
      eos.c[i] = std::sqrt(K / P.rho[i]);
      eos.G[i] = m.granular.shear_to_bulk() * K;
      // Time-step signal speed: bulk sound speed, floored (it vanishes as P -> 0), docs/model.md 1 and 3.
      eos.c_signal[i] = std::max(eos.c[i], cfg_.c_floor);
    } else {
      eos.p[i] = m.elastic.pressure(P.rho[i]);
      eos.c[i] = m.elastic.bulk_sound_speed();
      eos.G[i] = m.elastic.G;
      // The projectile's elastic (P-wave) speed bounds the step (docs/model.md 1).
      eos.c_signal[i] = m.elastic.vp();
    }
  }
}

namespace {

/// Constants of one evaluation's pair loop.
struct PairConstants {
  double h, h2, rc2, norm, inv_h2, alpha, beta, axis_r;
};

}  // namespace

/// The sums over one particle's neighbours (docs/model.md 1).
struct PairSums {
  double A[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  ///< sum V_j (v_j - v_i) (x) gradW
  double B[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  ///< sum m_j (v_j - v_i) (x) gradW
  double M[6] = {0, 0, 0, 0, 0, 0};                   ///< sum V_j gradW (x) (x_j - x_i): xx yy zz xy xz yz
  double ax = 0, ay = 0, az = 0, du = 0, du_visc = 0, mu_max = 0, gr = 0;
  double cs_max = 0;  ///< the fastest signal speed among the neighbours
  int count = 0;
};

namespace {

/// The kernel's gradient for one pair: grad_i W = F (x_i - x_j), with the separation.
struct PairGeometry {
  double dx, dy, dz, r2, F, gx, gy, gz;
};

/// Continuity, the velocity gradient and the kernel-correction moments (docs/model.md 1): the
/// neighbour's volume Vj and mass mB as the geometry weights them.
inline void addGradients(const PairGeometry& g, double dvx, double dvy, double dvz, double Vj, double mB, PairSums& s) {
  s.A[0][0] += Vj * dvx * g.gx; s.A[0][1] += Vj * dvx * g.gy; s.A[0][2] += Vj * dvx * g.gz;
  s.A[1][0] += Vj * dvy * g.gx; s.A[1][1] += Vj * dvy * g.gy; s.A[1][2] += Vj * dvy * g.gz;
  s.A[2][0] += Vj * dvz * g.gx; s.A[2][1] += Vj * dvz * g.gy; s.A[2][2] += Vj * dvz * g.gz;
  s.B[0][0] += mB * dvx * g.gx; s.B[0][1] += mB * dvx * g.gy; s.B[0][2] += mB * dvx * g.gz;
  s.B[1][0] += mB * dvy * g.gx; s.B[1][1] += mB * dvy * g.gy; s.B[1][2] += mB * dvy * g.gz;
  s.B[2][0] += mB * dvz * g.gx; s.B[2][1] += mB * dvz * g.gy; s.B[2][2] += mB * dvz * g.gz;
  const double VF = -Vj * g.F;  // gradW (x) (x_j - x_i) = -F dx (x) dx
  s.M[0] += VF * g.dx * g.dx; s.M[1] += VF * g.dy * g.dy; s.M[2] += VF * g.dz * g.dz;
  s.M[3] += VF * g.dx * g.dy; s.M[4] += VF * g.dx * g.dz; s.M[5] += VF * g.dy * g.dz;
}

/// Monaghan viscosity (docs/model.md 1), approaching pairs only: (v_i - v_j).(x_i - x_j) < 0.
inline double viscosity(const NeighbourData& a, const NeighbourData& b, const PairConstants& k, const PairGeometry& g,
                        double dvx, double dvy, double dvz, PairSums& s) {
  const double vr = -(dvx * g.dx + dvy * g.dy + dvz * g.dz);
  if (vr >= 0.0) return 0.0;
  const double mu = k.h * vr / (g.r2 + 0.01 * k.h2);
  s.mu_max = std::max(s.mu_max, -mu);
  return (-k.alpha * mu * 0.5 * (a.c + b.c) + k.beta * mu * mu) / (0.5 * (a.rho + b.rho));
}

/// 3d momentum, m_j [sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi I] . grad_i W, and energy (its
/// pressure and viscosity part). t: T_i + T_j (xx yy zz xy xz yz); vg: (v_j - v_i) . grad_i W.
inline void addMomentum3d(const NeighbourData& a, const NeighbourData& b, const PairGeometry& g, const double t[6],
                          double Pi, double vg, PairSums& s) {
  const double mj = b.m;
  s.ax += mj * ((t[0] - Pi) * g.gx + t[3] * g.gy + t[4] * g.gz);
  s.ay += mj * (t[3] * g.gx + (t[1] - Pi) * g.gy + t[5] * g.gz);
  s.az += mj * (t[4] * g.gx + t[5] * g.gy + (t[2] - Pi) * g.gz);
  s.du -= 0.5 * mj * (a.pr + b.pr + Pi) * vg;
  s.du_visc -= 0.5 * mj * Pi * vg;
}

/// r-z momentum and energy (Brookshaw; Garcia-Senz et al. 2009): with the mass per radian
/// m_j r_j and the planar density eta = rho r, (1/eta) div(r sigma) = sum_j m_j r_j (T_i + T_j) .
/// grad W, T = sigma / (rho^2 r). The (sigma_rr) / r and sigma_rz / r hoop terms are inside this
/// sum; only -sigma_tt / (rho r) is left for the particle (finishParticle).
///
/// Viscosity. Pi is a pair pressure (Pi ~ q / rho^2) and, like p, isotropic: its hoop component
/// q_tt = q_rr cancels the q_rr / r of div(r sigma), so in r it exerts only -grad q / rho, the
/// planar sum m_j Pi d_r W (the area-weighted form of Petschek & Libersky 1993). In z it is the
/// r-weighted m_j r_j Pi (1/r_i + 1/r_j) / 2 d_z W, whose pair forces between two rings are
/// equal and opposite, so axial momentum is conserved to round-off (radial momentum is not a
/// conserved quantity in r-z). Weighting the r part by r as well, as before, left a spurious
/// inward force of order q / (2 rho r) on every compressed ring, largest next to the axis: it
/// held the projectile back, and the rz crater at h = r_p was 32% smaller than the 3d quarter's
/// (docs/validation.md). rj, wj = r_j / r_i: the neighbour's regularised radius and weight.
inline void addMomentumRZ(const NeighbourData& a, const NeighbourData& b, const PairGeometry& g, const double t[6],
                          double Pi, double vg, double inv_ri, double ri, double rj, double wj, PairSums& s) {
  const double mj = b.m;
  const double mr = mj * rj, Pz = 0.5 * Pi * (inv_ri + 1.0 / rj);
  s.gr += mr * g.gx;  // sum_j m_j r_j d_r W: the discrete grad(eta) of the hoop balance
  s.ax += mr * (t[0] * g.gx + t[3] * g.gy + t[4] * g.gz) - mj * Pi * g.gx;
  s.ay += mr * (t[3] * g.gx + t[1] * g.gy + t[5] * g.gz);  // gy = 0 in r-z: the theta row is the hoop term
  s.az += mr * (t[4] * g.gx + t[5] * g.gy + (t[2] - Pz) * g.gz);
  // Pressure part: the pairwise counterpart of the momentum sum, m_j r_j (p_i / (rho_i^2 r_i) +
  // p_j / (rho_j^2 r_j)) = m_j (w_j p_i / rho_i^2 + p_j / rho_j^2).
  s.du -= 0.5 * mj * (wj * a.pr + b.pr) * vg;
  // Viscous heating: half of minus the power of the pair's viscous forces above (planar in r,
  // r-weighted in z) per unit ring mass of i, so that the semi-discrete budget closes. It
  // includes the work of the viscous pressure on the hoop strain (the r_i v_r,i - r_j v_r,j),
  // and reduces to the 3d m_j Pi (v_i - v_j) . grad W / 2 for r_i = r_j.
  if (Pi != 0.0) {
    const double q = 0.5 * mj * Pi * inv_ri * (g.gx * (ri * a.vx - rj * b.vx) + 0.5 * (ri + rj) * g.gz * (a.vz - b.vz));
    s.du += q;
    s.du_visc += q;
  }
}

/// One neighbour b of particle a (inv_ri, ri: the regularised radius of a in rz), added to the
/// sums: continuity and the velocity gradient, momentum and energy, Monaghan viscosity. RZ is
/// the geometry, a compile-time policy: in 3d the ring weights are 1 and drop out exactly.
template <bool RZ>
inline void addPair(const NeighbourData& a, const NeighbourData& b, const PairConstants& k, double inv_ri, double ri,
                    PairSums& s) {
  PairGeometry g;
  g.dx = a.x - b.x; g.dy = a.y - b.y; g.dz = a.z - b.z;
  g.r2 = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
  if (g.r2 >= k.rc2) return;
  ++s.count;
  s.cs_max = std::max(s.cs_max, b.cs);
  const double W = k.norm * std::exp(-g.r2 * k.inv_h2);
  g.F = -2.0 * k.inv_h2 * W;
  g.gx = g.F * g.dx; g.gy = g.F * g.dy; g.gz = g.F * g.dz;
  const double dvx = b.vx - a.vx, dvy = b.vy - a.vy, dvz = b.vz - a.vz;
  const double vg = dvx * g.gx + dvy * g.gy + dvz * g.gz;
  // r-z: the velocity gradient that is the exact counterpart of the r-weighted momentum sum
  // below weights each neighbour by r_j / r_i, (1/eta_i) sum_j m_j r_j (...) with eta = rho r.
  // With the plain planar weights the strain rate near the axis (r_j / r_i up to 3 between the
  // first two rings) was not conjugate to the force, and a smooth shear mode of the axis rings
  // grew by e every ~20 h / V_p whatever the time step (measured on the P-wave column).
  const double rj = RZ ? std::max(std::abs(b.x), k.axis_r) : 1.0;  // r-z: regularised |r_j|
  const double wj = RZ ? rj * inv_ri : 1.0;
  addGradients(g, dvx, dvy, dvz, RZ ? b.V * wj : b.V, RZ ? b.m * wj : b.m, s);
  const double Pi = viscosity(a, b, k, g, dvx, dvy, dvz, s);
  const double t[6] = {a.T[0] + b.T[0], a.T[1] + b.T[1], a.T[2] + b.T[2],
                       a.T[3] + b.T[3], a.T[4] + b.T[4], a.T[5] + b.T[5]};
  if constexpr (RZ) addMomentumRZ(a, b, g, t, Pi, vg, inv_ri, ri, rj, wj, s);
  else addMomentum3d(a, b, g, t, Pi, vg, s);
}

}  // namespace

void RateEvaluator::packNeighbourData(const Particles& P, const std::vector<uint8_t>* needed) {
  const size_t n = P.size();
  data_.resize(n);
  const bool rz = cfg_.geometry == Geometry::RZ;
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    if (needed && !(*needed)[i]) continue;
    NeighbourData& d = data_[i];
    d.x = P.x[i].x(); d.y = P.x[i].y(); d.z = P.x[i].z();
    d.vx = P.v[i].x(); d.vy = P.v[i].y(); d.vz = P.v[i].z();
    d.rho = P.rho[i];
    d.m = sphMass(P, i);
    d.V = d.m / d.rho;
    d.c = eos_.c[i];
    d.cs = eos_.c_signal[i];
    const double ir2 = 1.0 / (d.rho * d.rho);
    d.pr = eos_.p[i] * ir2;
    const Mat3& S = P.S[i];
    d.T[0] = (S(0, 0) - eos_.p[i]) * ir2;
    d.T[1] = (S(1, 1) - eos_.p[i]) * ir2;
    d.T[2] = (S(2, 2) - eos_.p[i]) * ir2;
    d.T[3] = S(0, 1) * ir2;
    d.T[4] = S(0, 2) * ir2;
    d.T[5] = S(1, 2) * ir2;
    if (rz) {
      // r-z: the pair sums carry r sigma / eta^2 with eta = rho r (see the momentum sum).
      const double ir = 1.0 / std::max(d.x, cfg_.axisRadius());
      for (double& t : d.T) t *= ir;
    }
  }
}

void RateEvaluator::evaluate(const Particles& P, Rates& out) { evaluateSome(P, out, nullptr, nullptr); }

void RateEvaluator::evaluate(const Particles& P, Rates& out, const std::vector<uint8_t>& active,
                             const std::vector<uint8_t>& needed) {
  evaluateSome(P, out, &active, &needed);
}

void RateEvaluator::evaluateSome(const Particles& P, Rates& out, const std::vector<uint8_t>* active,
                                 const std::vector<uint8_t>* needed) {
  const size_t n = P.size();
  computeEos(P, eos_, needed);
  out.resize(n);
  neighbours_.resize(n, 0);
  packNeighbourData(P, needed);
  if (needsRebuild(P)) rebuild(P);
  // The packed copy in the list's sorted order, ghosts refreshed from their sources.
  packed_.resize(packed_src_.size());
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < packed_src_.size(); ++k) {
    const uint32_t s = packed_src_[k];
    packed_[k] = s < n ? data_[s] : ghostData(ghosts_[s - n]);
  }
  if (cfg_.geometry == Geometry::RZ) pairLoop<true>(P, out, active);
  else pairLoop<false>(P, out, active);
}

template <bool RZ>
void RateEvaluator::pairLoop(const Particles& P, Rates& out, const std::vector<uint8_t>* active) {
  const PairConstants k{cfg_.h, cfg_.h * cfg_.h, kernel_.radius2(), kernel_.norm(), kernel_.invH2(),
                        cfg_.alpha, cfg_.beta, cfg_.axisRadius()};
  double dt_min = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(dynamic, 256) reduction(min : dt_min)
  for (size_t r = 0; r < real_slots_.size(); ++r) {
    const uint32_t ki = real_slots_[r];
    const size_t i = packed_src_[ki];
    if (active && !(*active)[i]) continue;
    const NeighbourData& a = packed_[ki];
    PairSums s;
    const double inv_ri = RZ ? 1.0 / std::max(a.x, k.axis_r) : 1.0;
    const double ri = 1.0 / inv_ri;  // r-z: the regularised radius of i (as the weights see it)
    for (uint32_t q = list_start_[r]; q < list_start_[r + 1]; ++q) addPair<RZ>(a, packed_[list_[q]], k, inv_ri, ri, s);
    neighbours_[i] = s.count;
    out.dt[i] = finishParticle<RZ>(P, i, a, s, out);
    dt_min = std::min(dt_min, out.dt[i]);
  }
  out.dt_limit = dt_min;
}

template <bool RZ>
double RateEvaluator::finishParticle(const Particles& P, size_t i, const NeighbourData& a, const PairSums& s,
                                     Rates& out) const {
  const double axis_r = cfg_.axisRadius();
  const double rho = a.rho;
  const double hoop = RZ ? a.vx / std::max(a.x, axis_r) : 0.0;  // eps_tt = v_r / r
  Mat3 Ap;
  Ap << s.A[0][0], s.A[0][1], s.A[0][2], s.A[1][0], s.A[1][1], s.A[1][2], s.A[2][0], s.A[2][1], s.A[2][2];
  Ap(1, 1) += hoop;
  const double div = Ap.trace();
  out.drho[i] = -rho * div;
  const Mat3 gradv = strainRateGradient(P, i, Ap, s.M, hoop);
  const Mat3 eps = 0.5 * (gradv + gradv.transpose());
  const Mat3 Rot = 0.5 * (gradv - gradv.transpose());
  const Mat3& S = P.S[i];
  out.dS[i] = 2.0 * eos_.G[i] * (eps - eps.trace() / 3.0 * Mat3::Identity()) + S * Rot.transpose() + Rot * S;

  // Energy: the deviatoric work in the pair form that is the exact counterpart of the S_i term
  // of the momentum sum, (1/rho_i^2) sum_j m_j S_i : (v_j - v_i) (x) grad_i W, so that the
  // semi-discrete budget closes (a volume-weighted S : grad v / rho does not where neighbour
  // densities differ); plus, in rz, the work of the hoop force below, whose counterpart is
  // v_r / r times the same grad(eta) / rho factor (0.43 on the first ring, 0.91 far from the
  // axis at 2h; with the plain v_r / r the budget of a quick rz impact was off by 56% after 1 ms,
  // with the factor by 0.4%). The density and stress rates keep the exact hoop rate v_r / r.
  // The hoop factor grad(eta) / rho is 0.43 to 0.91 inside the sand, smaller at the free
  // surface, and negative where a particle has neighbours only at smaller r (an isolated ring,
  // the outer face of ejecta): there it would turn a hoop tension outward. A lone projectile ring
  // in tension ran away at 700 m/s that way (rz, h = 0.387 cm, energy error 5e6%). The factor is
  // kept >= 0. (R_rim at 50 ms is sensitive to this surface detail: docs/validation.md.)
  const double hoop_scale = RZ ? std::max(s.gr / rho, 0.0) : 0.0;
  double sB = 0.0;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) sB += S(x, y) * s.B[x][y];
  out.du[i] = s.du + sB / (rho * rho) + (RZ ? (S(1, 1) - eos_.p[i]) / rho * hoop * hoop_scale : 0.0);
  // Its viscous and deviatoric parts, for the energy partition (diagnostics only).
  out.du_viscous[i] = s.du_visc;
  out.du_deviatoric[i] = sB / (rho * rho) + (RZ ? S(1, 1) / rho * hoop * hoop_scale : 0.0);

  Vec3 acc(s.ax, s.ay, s.az);
  // r-z hoop term -sigma_tt / (rho r), scaled by the same discrete grad(eta) / rho that the T_i
  // part of the sum produces (exactly e_r only for an untruncated kernel away from the axis), so
  // that a uniform isotropic stress is in equilibrium to round-off: with the analytic term the
  // truncated 2h kernel left (1 - kappa) p / (rho r) and the axis ring 8e4 m/s^2 at 1e5 Pa
  // (measured).
  if (RZ) acc.x() += (eos_.p[i] - S(1, 1)) / (rho * std::max(a.x, axis_r)) * hoop_scale;
  acc.z() -= cfg_.gravity;
  if (cfg_.damping_rate > 0.0) acc -= cfg_.damping_rate * P.v[i];
  if (P.fixed[i]) acc.setZero();
  out.dv[i] = acc;
  return stableStep(P, i, div, s.mu_max, s.cs_max, acc);
}

Mat3 RateEvaluator::strainRateGradient(const Particles& P, size_t i, const Mat3& Ap, const double M[6],
                                       double hoop) const {
  // The velocity gradient of the stress rate: corrected, d_b v^a = (A L^T)_ab, L = M^-1
  // (docs/model.md 1), falling back to the plain one where M is near-singular.
  Mat3 gradv = Ap;
  if (!cfg_.kernel_correction || (!cfg_.correct_projectile && P.body[i] == kProjectile)) return gradv;
  Mat3 Mm;
  Mm << M[0], M[3], M[4], M[3], M[1], M[5], M[4], M[5], M[2];
  if (cfg_.geometry == Geometry::RZ) Mm(1, 1) = 1.0;
  const double det = Mm.determinant();
  const double scale = Mm.trace() / 3.0;
  if (std::abs(det) > 1e-3 * scale * scale * scale) {
    Mat3 Asph = Ap;
    Asph(1, 1) -= hoop;
    gradv = Asph * Mm.inverse().transpose();
    gradv(1, 1) += hoop;
  }
  return gradv;
}

double RateEvaluator::stableStep(const Particles& P, size_t i, double div, double mu_max, double cs_max,
                                 const Vec3& acc) const {
  // Courant with |div v|, viscosity, force (docs/model.md 1; Monaghan 1989). With individual
  // steps the signal speed is the fastest among the particle and its neighbours: a shock's
  // stiffened sand (c ~ 1 km/s at tens of MPa) sets the step of the quiet sand it is about to
  // reach, as the one global step (the minimum over all particles) does implicitly.
  const double h = cfg_.h;
  const double cs = cfg_.neighbour_signal ? std::max(eos_.c_signal[i], cs_max) : eos_.c_signal[i];
  double dt_i = cfg_.cfl * h / (cs + h * std::abs(div));
  // Viscous limit (Monaghan 1989 terms) beside, not on top of, the Courant signal speed, so that
  // at rest the Courant step of the model governs.
  const double visc = 0.6 * (cfg_.alpha * cs + cfg_.beta * mu_max);
  if (visc > 0.0) dt_i = std::min(dt_i, cfg_.cfl * h / visc);
  const double an = acc.norm();
  if (!P.fixed[i] && an > 0.0) dt_i = std::min(dt_i, 0.25 * std::sqrt(h / an));
  return dt_i;
}

}  // namespace crater
