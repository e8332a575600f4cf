#include "sph/rates.hpp"

#include "sph/pair_terms.hpp"
#include "sph/parallel_for.hpp"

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

void RateEvaluator::eosAt(const Particles& P, size_t i, EosState& eos, const std::vector<double>* pressure) const {
  const Material& m = materials_[P.material[i]];
  if (m.kind == MaterialKind::Granular) {
    const double p = pressure ? (*pressure)[i] : m.granular.pressure(P.rho[i]);
    const double K = m.granular.bulk_modulus(p, P.rho[i]);
    eos.p[i] = p;
    eos.c[i] = std::sqrt(K / P.rho[i]);
    eos.G[i] = m.granular.shear_to_bulk() * K;
    // Time-step signal speed: bulk sound speed, floored (it vanishes as P -> 0), docs/model.md 1 and 3.
    eos.c_signal[i] = std::max(eos.c[i], cfg_.c_floor);
  } else {
    eos.p[i] = pressure ? (*pressure)[i] : m.elastic.pressure(P.rho[i]);
    eos.c[i] = m.elastic.bulk_sound_speed();
    eos.G[i] = m.elastic.G;
    // The projectile's elastic (P-wave) speed bounds the step (docs/model.md 1).
    eos.c_signal[i] = m.elastic.vp();
  }
}

void RateEvaluator::computeEos(const Particles& P, EosState& eos) const {
  const size_t n = P.size();
  eos.p.resize(n);
  eos.c.resize(n);
  eos.c_signal.resize(n);
  eos.G.resize(n);
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) eosAt(P, i, eos);
}

void RateEvaluator::packParticle(const Particles& P, size_t i) {
  NeighbourData& d = data_[i];
  d.x = P.x[i].x(); d.y = P.x[i].y(); d.z = P.x[i].z();
  d.vx = P.v[i].x(); d.vy = P.v[i].y(); d.vz = P.v[i].z();
  d.rho = P.rho[i];
  d.m = sphMass(P, i);
  d.V = d.m / d.rho;
  d.c = eos_.c[i];
  d.cs = eos_.c_signal[i];
  d.vf = cfg_.viscosity_switch ? P.visc_factor[i] : 1.0;
  d.h = smoothingLength(P, i);
  d.body = double(P.body[i]);
  const double ir2 = 1.0 / (d.rho * d.rho);
  d.pr = eos_.p[i] * ir2;
  const Mat3& S = P.S[i];
  d.T[0] = (S(0, 0) - eos_.p[i]) * ir2;
  d.T[1] = (S(1, 1) - eos_.p[i]) * ir2;
  d.T[2] = (S(2, 2) - eos_.p[i]) * ir2;
  d.T[3] = S(0, 1) * ir2;
  d.T[4] = S(0, 2) * ir2;
  d.T[5] = S(1, 2) * ir2;
  d.ir = 1.0;
  if (cfg_.geometry == Geometry::RZ) {
    // r-z: the pair sums carry r sigma / eta^2 with eta = rho r (see the momentum sum).
    const double ir = 1.0 / std::max(d.x, cfg_.axisRadius());
    for (double& t : d.T) t *= ir;
    d.ir = 1.0 / std::max(std::fabs(d.x), cfg_.axisRadius());  // as the pair terms' r_j (ghostData)
  }
}

void RateEvaluator::sizeBuffers(size_t n, Rates& out) {
  eos_.p.resize(n);
  eos_.c.resize(n);
  eos_.c_signal.resize(n);
  eos_.G.resize(n);
  out.resize(n);
  neighbours_.resize(n, 0);
  data_.resize(n);
  packed_.resize(packed_src_.size());
}

void RateEvaluator::packAll(const Particles& P, Rates& out, const std::vector<double>* pressure) {
  const size_t n = P.size();
  sizeBuffers(n, out);
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    eosAt(P, i, eos_, pressure);
    packParticle(P, i);
  }
  // The packed copy in the list's sorted order, ghosts refreshed from their sources.
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < packed_src_.size(); ++k) {
    const uint32_t s = packed_src_[k];
    packed_[k] = s < n ? data_[s] : ghostData(ghosts_[s - n]);
  }
}

void RateEvaluator::packSome(const Particles& P, Rates& out, const std::vector<uint32_t>& needed,
                             const std::vector<double>* pressure) {
  const size_t n = P.size();
  sizeBuffers(n, out);
  parallelFor(needed.size(), [&](size_t q) {
    const size_t i = needed[q];
    eosAt(P, i, eos_, pressure);
    packParticle(P, i);
    packed_[real_slots_[row_of_[i]]] = data_[i];
    for (uint32_t g = ghost_start_[i]; g < ghost_start_[i + 1]; ++g)
      packed_[ghost_slots_[g]] = ghostData(ghosts_[packed_src_[ghost_slots_[g]] - n]);
  });
}

void RateEvaluator::evaluate(const Particles& P, Rates& out) {
  if (needsRebuild(P)) rebuild(P);
  packAll(P, out);
  runPairLoop(P, out, nullptr);
}

void RateEvaluator::evaluate(const Particles& P, Rates& out, const std::vector<uint32_t>& active,
                             const std::vector<uint32_t>* needed, const std::vector<double>* pressure) {
  if (needed) packSome(P, out, *needed, pressure);
  else packAll(P, out, pressure);
  runPairLoop(P, out, &active);
}

void RateEvaluator::runPairLoop(const Particles& P, Rates& out, const std::vector<uint32_t>* active) {
  const bool rz = cfg_.geometry == Geometry::RZ;
  if (cfg_.tensionless_contact) {
    if (cfg_.variable_h) {
      if (rz) pairLoop<true, true, true>(P, out, active);
      else pairLoop<false, true, true>(P, out, active);
    } else {
      if (rz) pairLoop<true, false, true>(P, out, active);
      else pairLoop<false, false, true>(P, out, active);
    }
  } else if (cfg_.variable_h) {
    if (rz) pairLoop<true, true, false>(P, out, active);
    else pairLoop<false, true, false>(P, out, active);
  } else {
    if (rz) pairLoop<true, false, false>(P, out, active);
    else pairLoop<false, false, false>(P, out, active);
  }
}

template <bool RZ, bool VarH, bool Tensionless>
void RateEvaluator::pairLoop(const Particles& P, Rates& out, const std::vector<uint32_t>* active) {
  PairConstants k{cfg_.h, cfg_.h * cfg_.h, kernel_.radius2(), kernel_.norm(), kernel_.invH2(),
                  cfg_.alpha, cfg_.beta, cfg_.axisRadius()};
  if (VarH) {
    // The cut-off in units of h_ab^2 and the normalisation without h (docs/model.md 1c).
    const double rc = cfg_.support * (1.0 + GaussianKernel::kTieTolerance);
    k.rc2 = rc * rc;
    k.norm1 = std::pow(1.0 / std::sqrt(M_PI), cfg_.dim());
  }
  // The rates of the q-th particle (of the list, or of the sorted order); returns its step.
  const size_t count = active ? active->size() : real_slots_.size();
  auto one = [&](size_t q, NeighbourSet& nb) {
    const size_t r = active ? row_of_[(*active)[q]] : q;
    const uint32_t ki = real_slots_[r];
    const size_t i = packed_src_[ki];
    const NeighbourData& a = packed_[ki];
    nb.gather<RZ, VarH>(a, packed_, list_.data() + list_start_[r], list_start_[r + 1] - list_start_[r], k.rc2);
    nb.computeKernel<RZ, VarH>(a, k.inv_h2);
    const double inv_ri = RZ ? 1.0 / std::max(a.x, k.axis_r) : 1.0;
    const double ri = 1.0 / inv_ri;  // r-z: the regularised radius of i (as the weights see it)
    LaneSums lanes;
    for (size_t q0 = 0; q0 < nb.padded(); q0 += kLanes) addPairs<RZ, VarH, Tensionless>(a, nb, q0, k, inv_ri, ri, lanes);
    PairSums s = lanes.total(int(nb.size()));
    if (VarH && P.fixed[i]) s.step_h = wallStepH(P, a, nb);
    neighbours_[i] = s.count;
    out.dt[i] = finishParticle<RZ>(P, i, a, s, out);
    return out.dt[i];
  };
  double dt_min = std::numeric_limits<double>::infinity();
  if (count < kSerialBelow) {
    static thread_local NeighbourSet nb;  // kept: its buffers are not allocated again
    for (size_t q = 0; q < count; ++q) dt_min = std::min(dt_min, one(q, nb));
  } else {
#pragma omp parallel
    {
      NeighbourSet nb;  // this thread's neighbours of one particle
#pragma omp for schedule(dynamic, 256) reduction(min : dt_min)
      for (size_t q = 0; q < count; ++q) dt_min = std::min(dt_min, one(q, nb));
    }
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
  // Continuity (docs/model.md 1): the paper's -rho_i sum_j V_j (v_j - v_i) . grad W, or with
  // numerics.continuity = "mass" (1e) -sum_j m_j (v_j - v_i) . grad W = -tr B, the rate of the
  // summation density: a neighbour whose own density has fallen does not count for more volume,
  // so loose sand has no feedback that drives its densities through zero. rz: the ring weights
  // r_j / r_i are in B as in A, and the hoop rate -rho v_r / r stays.
  const Mat3 gradv = strainRateGradient(P, i, Ap, s.M, hoop);
  // numerics.continuity = "corrected" (1e): the divergence of the corrected gradient, which is
  // exact for a linear velocity field also where the kernel is truncated (a free surface, a thin
  // sheet: there the plain one counts the velocity's change across the sheet only in part). rz:
  // gradv carries the hoop rate v_r / r. Where the correction is off, or M is not well
  // conditioned (wellConditioned: a stricter test than the stress rate's fallback, with which
  // the a = 1 column went non-finite at 0.165 s at both h), the plain one.
  if (cfg_.corrected_continuity && wellConditioned(s.M)) out.drho[i] = -rho * gradv.trace();
  else out.drho[i] = cfg_.mass_continuity ? -(s.B[0][0] + s.B[1][1] + s.B[2][2]) - rho * hoop : -rho * div;
  // numerics.density_floor (docs/model.md 1e): a granular particle dilates no further than
  // density_floor rho_0. Below rho_0 its pressure is 0 whatever its density (docs/model.md 3), so
  // the floor changes no pressure force of its own; it bounds the volume m / rho it carries into
  // its neighbours' sums and the 1 / rho of its stress and viscous terms. Two grains flying apart
  // at a column's front, each the other's only neighbour, fed that volume back until their
  // densities went from 1500 through 0.05 kg/m^3 to NaN (glass a = 1, 0.129 cm, corrected); a
  // cloud of a contact zone's fine ejecta, landed at r = 12.4 cm among coarse sand, went from
  // 0.01 rho_0 to NaN in 2.5 ms (the paper's continuity, 0.194 cm, 180 ms).
  if (cfg_.density_floor > 0.0 && out.drho[i] < 0.0) {
    const Material& m = materials_[P.material[i]];
    if (m.kind == MaterialKind::Granular && rho <= cfg_.density_floor * m.granular.rho0()) out.drho[i] = 0.0;
  }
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
  out.dvisc_factor[i] = viscosityFactorRate(P, i, Ap);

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
  return stableStep(P, i, div, s.mu_max, s.cs_max, acc, s.step_h);
}

double RateEvaluator::wallStepH(const Particles& P, const NeighbourData& a, const NeighbourSet& nb) const {
  // A fixed particle's rates (density, stress, energy) come from its moving neighbours alone: a
  // pair of wall particles has no relative velocity, so it adds exactly 0 to div v, the strain
  // rate and the viscosity. Its step therefore follows the length of those pairs, h_ab (docs/
  // model.md 1c), not its own h: the graded wall is two layers of spacing about h beside sand of
  // h_far, and at its own h it stepped at the fine zone's rate (a quarter of a 3d quarter's
  // particles). With no moving neighbour, its own h.
  const size_t n = P.size();
  double h_min = std::numeric_limits<double>::infinity();
  for (size_t q = 0; q < nb.size(); ++q) {
    const NeighbourData* b = nb.at(q)[0];
    const uint32_t src = packed_src_[size_t(b - packed_.data())];
    const uint32_t j = src < n ? src : ghosts_[src - n].src;  // a ghost is fixed as its source is
    if (!P.fixed[j]) h_min = std::min(h_min, 0.5 * (a.h + b->h));
  }
  return std::isfinite(h_min) ? h_min : 0.0;
}

double RateEvaluator::viscosityFactorRate(const Particles& P, size_t i, const Mat3& gradv) const {
  // Morris & Monaghan (1997), docs/model.md 1b: compression (div v < 0) drives the factor up to
  // 1 within a few steps of a shock's arrival; elsewhere it decays to f_min over a few smoothing
  // lengths of travel at the signal speed (the floored bulk c in the sand, the P-wave speed in
  // the projectile), tau = h / (decay c). The projectile keeps the full coefficients: its few
  // rings (8 at h = 0.258 cm in rz) ring undamped at a tenth of them and the midpoint scheme
  // feeds the ringing (energy error 11x the impact energy by 10 ms, docs/validation.md).
  if (!cfg_.viscosity_switch || P.body[i] == kProjectile) return 0.0;
  const double f = P.visc_factor[i];
  const double div = gradv.trace();
  const double h = smoothingLength(P, i);
  double source = std::max(-div, 0.0) * (1.0 - f);
  if (cfg_.balsara_limiter) {
    // Balsara (1995): the share of compression in the velocity gradient, ~1 in a shock, ~0 in a
    // shear flow whose div v is noise; 1e-4 c / h keeps it finite at rest. In rz only the
    // theta component d_z v_r - d_r v_z is left (gradv has no theta derivatives).
    const Vec3 curl(gradv(2, 1) - gradv(1, 2), gradv(0, 2) - gradv(2, 0), gradv(1, 0) - gradv(0, 1));
    source *= std::abs(div) / (std::abs(div) + curl.norm() + 1e-4 * eos_.c_signal[i] / h);
  }
  return source - (f - cfg_.visc_factor_min) * cfg_.switch_decay * eos_.c_signal[i] / h;
}

Mat3 RateEvaluator::momentMatrix(const double M[6]) const {
  Mat3 Mm;
  Mm << M[0], M[3], M[4], M[3], M[1], M[5], M[4], M[5], M[2];
  if (cfg_.geometry == Geometry::RZ) Mm(1, 1) = 1.0;
  return Mm;
}

bool RateEvaluator::wellConditioned(const double M[6]) const {
  const Mat3 Mm = momentMatrix(M);
  const double scale = Mm.trace() / 3.0;
  return Mm.determinant() > 0.1 * scale * scale * scale;
}

Mat3 RateEvaluator::strainRateGradient(const Particles& P, size_t i, const Mat3& Ap, const double M[6],
                                       double hoop) const {
  // The velocity gradient of the stress rate: corrected, d_b v^a = (A L^T)_ab, L = M^-1
  // (docs/model.md 1), falling back to the plain one where M is near-singular.
  Mat3 gradv = Ap;
  if (!cfg_.kernel_correction || (!cfg_.correct_projectile && P.body[i] == kProjectile)) return gradv;
  const Mat3 Mm = momentMatrix(M);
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
                                 const Vec3& acc, double step_h) const {
  // Courant with |div v|, viscosity, force (docs/model.md 1; Monaghan 1989). With individual
  // steps the signal speed is the fastest among the particle and its neighbours: a shock's
  // stiffened sand (c ~ 1 km/s at tens of MPa) sets the step of the quiet sand it is about to
  // reach, as the one global step (the minimum over all particles) does implicitly.
  // A coarse particle of a graded target steps longer; a fixed one as its pairs with moving
  // neighbours (step_h, wallStepH).
  const double h = step_h > 0.0 ? step_h : smoothingLength(P, i);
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
