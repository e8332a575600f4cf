#include "measure/shock_attenuation.hpp"

#include <cmath>

#include "power_law_fit.hpp"

namespace crater {

namespace {

/// Distance from a point below the surface to the nearest container wall or floor [m].
double distanceToWall(const TargetSpec& T, double wall, const Vec3& x) {
  const double rh = std::hypot(x.x(), x.y()), d = -x.z();
  switch (T.shape) {
    case TargetShape::Hemisphere:
      return T.walls == WallKind::Shell ? T.radius - wall - std::hypot(rh, d) : T.radius - wall - d;
    case TargetShape::Cylinder:
      return std::min(T.depth - wall - d, T.walls == WallKind::Shell ? T.radius - wall - rh : 1e30);
    case TargetShape::Box: {
      double m = T.depth - wall - d;
      if (T.walls == WallKind::Shell && !T.periodic)
        m = std::min({m, 0.5 * T.size_x - wall - std::abs(x.x()), 0.5 * T.size_y - wall - std::abs(x.y())});
      return m;
    }
  }
  return 1e30;
}

/// Fits P/P_0 = 10^B (l/r_p)^(-alpha); nothing with fewer than 3 points.
AttenuationFit fitAttenuation(const std::vector<double>& l, const std::vector<double>& p) {
  AttenuationFit a;
  if (l.size() < 3) return a;
  const auto f = analysis::fitPowerLaw(l, p);
  a.fitted = true;
  a.alpha = -f.exponent;
  a.se_alpha = f.se_exponent;
  a.B = f.log10_coefficient;
  a.se_B = f.se_log10_coefficient;
  a.points = f.n;
  return a;
}

}  // namespace

void ShockAttenuation::configure(const Scene& s, double P0, double wall) {
  target_ = s.target;
  h_ = s.h;
  r_p_ = s.projectile.present ? s.projectile.radius : 0.005;
  P0_ = P0;
  wall_ = wall;
}

void ShockAttenuation::start(size_t n) {
  peak_dp_.assign(n, 0.0);
  arrived_ = false;
  t_arrival_ = 0.0;
  att_l_.clear();
  att_p_.clear();
}

void ShockAttenuation::afterStep(double t, const Particles& P, const std::vector<Material>& mats,
                                 const StrikeState& strike) {
  updatePeaks(P, mats, strike);
  if (arrived_) return;
  const size_t n = std::min(P.size(), peak_dp_.size());
  auto pressure = [&](size_t i) { return mats[P.material[i]].pressure(P.rho[i]); };
  // Shock arrival: the first time a moving particle within 2h of the container has a pressure
  // change larger than P_0. Then the snapshot of every target particle's pressure against l.
  for (size_t i = 0; i < n && !arrived_; ++i) {
    if (!movingTarget(P, i) || strike.x0[i].z() >= 0.0) continue;
    if (distanceToWall(target_, wall_, strike.x0[i]) < 2.0 * h_ && std::abs(pressure(i) - strike.p0[i]) > P0_)
      arrived_ = true;
  }
  if (!arrived_) return;
  t_arrival_ = t;
  for (size_t i = 0; i < n; ++i) {
    if (!movingTarget(P, i)) continue;
    att_l_.push_back(P.x[i].norm() / r_p_);
    att_p_.push_back(pressure(i) / P0_);
  }
}

void ShockAttenuation::updatePeaks(const Particles& P, const std::vector<Material>& mats, const StrikeState& strike,
                                   const std::vector<uint32_t>* only) {
  const size_t n = std::min(P.size(), peak_dp_.size());
  const size_t count = only ? only->size() : n;
  // One equation-of-state call per particle (below run-to-run noise: docs/performance.md); with
  // individual steps the listed subset is most of the sand at some stages, so it is shared too.
#pragma omp parallel for schedule(static)
  for (size_t q = 0; q < count; ++q) {
    const size_t i = only ? (*only)[q] : q;
    if (i < n && movingTarget(P, i))
      peak_dp_[i] = std::max(peak_dp_[i], mats[P.material[i]].pressure(P.rho[i]) - strike.p0[i]);
  }
}

AttenuationResult ShockAttenuation::attenuation() const {
  AttenuationResult a;
  a.arrived = arrived_;
  a.t_arrival = t_arrival_;
  a.particles = att_l_.size();
  std::vector<double> l, p;
  for (size_t i = 0; i < att_l_.size(); ++i)
    if (att_l_[i] > 1.0 && att_p_[i] > 0.0) {
      l.push_back(att_l_[i]);
      p.push_back(att_p_[i]);
    }
  a.fit = fitAttenuation(l, p);
  return a;
}

PeakPressureResult ShockAttenuation::peakPressure(const StrikeState& strike, double fit_limit) const {
  // Beside the snapshot (which depends on the moment the "arrival" threshold fires, and mixes
  // the lithostatic pressure in): the most strongly shocked particle of each distance bin
  // (width h, the way the peak accelerations are binned), fitted to dP/P_0 = 10^B (l/r_p)^(-alpha)
  // from 2 r_p (outside the isobaric core) to 2h inside the wall. It compares runs that differ
  // in geometry or resolution like with like.
  PeakPressureResult out;
  std::vector<double> bin_dp;
  for (size_t i = 0; i < strike.x0.size() && i < peak_dp_.size(); ++i) {
    if (peak_dp_[i] <= 0.0) continue;
    const size_t b = size_t(strike.x0[i].norm() / h_);
    if (b >= bin_dp.size()) bin_dp.resize(b + 1, 0.0);
    bin_dp[b] = std::max(bin_dp[b], peak_dp_[i]);
  }
  std::vector<double> l, p;
  for (size_t b = 0; b < bin_dp.size(); ++b) {
    if (bin_dp[b] <= 0.0) continue;
    const double dist = (double(b) + 0.5) * h_;
    out.curve.push_back({dist / r_p_, bin_dp[b] / P0_});
    if (dist >= 2.0 * r_p_ && dist <= fit_limit) {
      l.push_back(dist / r_p_);
      p.push_back(bin_dp[b] / P0_);
    }
  }
  out.fit_range = {2.0, fit_limit / r_p_};
  out.fit = fitAttenuation(l, p);
  return out;
}

CsvTable ShockAttenuation::table() const {
  CsvTable t;
  t.columns = {"l_over_rp", "P_over_P0"};
  for (size_t i = 0; i < att_l_.size(); ++i) t.rows.push_back({att_l_[i], att_p_[i]});
  return t;
}

void ShockAttenuation::save(BinaryWriter& w) const {
  w.put(arrived_); w.put(t_arrival_); w.put(att_l_); w.put(att_p_); w.put(peak_dp_);
}

void ShockAttenuation::load(BinaryReader& r) {
  r.get(arrived_); r.get(t_arrival_); r.get(att_l_); r.get(att_p_); r.get(peak_dp_);
}

}  // namespace crater
