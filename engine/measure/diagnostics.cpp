#include "measure/diagnostics.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "power_law_fit.hpp"
#include "scene/setup.hpp"
#include "io/atomic_file.hpp"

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

nlohmann::json fitJson(const analysis::PowerLawFit& f) {
  return {{"coefficient", f.coefficient()}, {"log10_coefficient", f.log10_coefficient},
          {"se_log10_coefficient", f.se_log10_coefficient}, {"exponent", f.exponent},
          {"se_exponent", f.se_exponent}, {"n", f.n}};
}

/// Fits P/P_0 = 10^B (l/r_p)^(-alpha) (MODEL.md 6) and stores alpha, B, their standard errors
/// and the point count in `j`; nothing with fewer than 3 points.
void putAttenuationFit(nlohmann::json& j, const std::vector<double>& l, const std::vector<double>& p) {
  if (l.size() < 3) return;
  const auto f = analysis::fitPowerLaw(l, p);
  j["alpha"] = -f.exponent;
  j["se_alpha"] = f.se_exponent;
  j["B"] = f.log10_coefficient;
  j["se_B"] = f.se_log10_coefficient;
  j["fit_points"] = f.n;
}

}  // namespace

void ImpactDiagnostics::configure(const Scene& s, const Material& target, const RateEvaluator& ev) {
  enabled_ = s.geometry == Geometry::ThreeD || s.geometry == Geometry::RZ;
  h_ = s.h;
  kernel_ = ev.kernel();
  rc_ = kernel_.radius();
  target_ = s.target;
  wall_reach_ = wallThickness(s);
  r_p_ = s.projectile.present ? s.projectile.radius : 0.005;
  const auto& g = target.granular;
  // P_0 = rho_0 g r_p (MODEL.md 6); c_s0 is taken as V_p at P_0.
  P0_ = std::max(g.rho0() * s.gravity * r_p_, 1e-12);
  cs0_ = g.vp(P0_);
  // Probe cadence: by default fine enough to see the slowest wave (V_p at P_0) cross a lattice
  // spacing twice, so that the first motion and the peaks are resolved in a long run too (at
  // end_time / 2000 a 0.3 s run sampled every 150 us, longer than the first pulse at 5 cm; the
  // reference rz run reported first motions of either sign). probes.csv keeps the coarser
  // end_time / 2000 cadence. A given probe_interval is used for both.
  const double out_interval = s.run.end_time / 2000.0;
  interval_ = s.diagnostics.probe_interval > 0 ? s.diagnostics.probe_interval
                                               : std::min(out_interval, 0.5 * s.h / cs0_);
  output_every_ = s.diagnostics.probe_interval > 0 ? 1 : std::max<long>(1, std::lround(out_interval / interval_));
  probes_.clear();
  for (double d : s.diagnostics.probe_depths)
    for (double r : s.diagnostics.probe_distances) probes_.push_back(Probe{d, r, {}, {}, 0});
}

void ImpactDiagnostics::start(const Particles& P, const RateEvaluator& ev) {
  for (auto& p : probes_) {
    p.az.clear();
    p.ar.clear();
    p.inside = 0;
  }
  t_samples_.clear();
  next_sample_ = 0.0;
  x0_ = P.x;
  EosState eos;
  ev.computeEos(P, eos);
  p0_ = eos.p;
  peak_az_.assign(P.size(), 0.0);
  peak_dp_.assign(P.size(), 0.0);
  core_peak_ = 0.0;
  core_peak_t_ = 0.0;
  core_seen_ = 0;
  arrived_ = false;
  t_arrival_ = 0.0;
  att_l_.clear();
  att_p_.clear();
}

void ImpactDiagnostics::sampleProbes(double t, const Particles& P, const Rates& r) {
  // Shepard-normalised kernel interpolation of the particles' accelerations at each probe:
  // a(x) = sum_j V_j a_j W_j / sum_j V_j W_j over target particles (MODEL.md 6). Probes lie
  // on the +x axis (y = 0), so a mirror plane at y = 0 changes neither sum's ratio.
  t_samples_.push_back(t);
  for (auto& pr : probes_) {
    const Vec3 at(pr.distance, 0.0, -pr.depth);
    double sw = 0.0, sz = 0.0, sr = 0.0;
    for (size_t j = 0; j < P.size(); ++j) {
      if (P.body[j] != kTarget || P.fixed[j]) continue;
      const double r2 = (P.x[j] - at).squaredNorm();
      if (r2 >= rc_ * rc_) continue;
      const double w = kernel_.value(r2) * P.mass[j] / P.rho[j];
      sw += w;
      sz += w * r.dv[j].z();
      sr += w * r.dv[j].x();
    }
    if (sw > 0) pr.inside = 1;
    pr.az.push_back(sw > 0 ? sz / sw : 0.0);
    pr.ar.push_back(sw > 0 ? sr / sw : 0.0);
  }
}

void ImpactDiagnostics::afterStep(double t, const Particles& P, const Rates& r, const RateEvaluator& ev) {
  if (!enabled_) return;
  const size_t n = std::min(P.size(), peak_az_.size());
  const auto& mats = ev.materials();
  auto pressure = [&](size_t i) { return mats[P.material[i]].pressure(P.rho[i]); };
  // Per-particle maxima: independent, so the same in any thread order. The pressure of the new
  // state is one equation-of-state call per particle (below run-to-run noise: docs/performance.md).
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    if (P.body[i] != kTarget || P.fixed[i]) continue;
    const double az = r.dv[i].z();
    if (std::abs(az) > std::abs(peak_az_[i])) peak_az_[i] = az;
    peak_dp_[i] = std::max(peak_dp_[i], pressure(i) - p0_[i]);
  }
  if (t >= next_sample_) {
    sampleProbes(t, P, r);
    next_sample_ += interval_;
  }
  // Isobaric core: the peak pressure within l <= r_p of the impact point (MODEL.md 6).
  for (size_t i = 0; i < n; ++i) {
    if (P.body[i] != kTarget || P.fixed[i]) continue;
    if (P.x[i].squaredNorm() > r_p_ * r_p_) continue;
    core_seen_ = 1;
    const double p = pressure(i);
    if (p > core_peak_) {
      core_peak_ = p;
      core_peak_t_ = t;
    }
  }
  // Shock arrival: the first time a moving particle within 2h of the container has a pressure
  // change larger than P_0. Then the snapshot of every target particle's pressure against l.
  if (!arrived_) {
    for (size_t i = 0; i < n && !arrived_; ++i) {
      if (P.body[i] != kTarget || P.fixed[i] || x0_[i].z() >= 0.0) continue;
      if (distanceToWall(target_, wall_reach_, x0_[i]) < 2.0 * h_ && std::abs(pressure(i) - p0_[i]) > P0_) arrived_ = true;
    }
    if (arrived_) {
      t_arrival_ = t;
      for (size_t i = 0; i < n; ++i) {
        if (P.body[i] != kTarget || P.fixed[i]) continue;
        att_l_.push_back(P.x[i].norm() / r_p_);
        att_p_.push_back(pressure(i) / P0_);
      }
    }
  }
}

nlohmann::json ImpactDiagnostics::finish(const CraterMetrics& crater, const std::string& dir) const {
  nlohmann::json out;
  if (!enabled_) return out;
  namespace fs = std::filesystem;
  // ---- probes ----
  nlohmann::json probes = nlohmann::json::array();
  for (const auto& pr : probes_) {
    size_t k = 0;
    for (size_t s = 0; s < pr.az.size(); ++s)
      if (std::abs(pr.az[s]) > std::abs(pr.az[k])) k = s;
    double ar = 0.0;
    for (double v : pr.ar)
      if (std::abs(v) > std::abs(ar)) ar = v;
    // First motion: the sign of the first sample above 10% of the peak magnitude.
    std::string first = "none";
    double t_first = 0.0;
    for (size_t s = 0; s < pr.az.size() && !pr.az.empty(); ++s)
      if (std::abs(pr.az[s]) > 0.1 * std::abs(pr.az[k]) && pr.az[k] != 0.0) {
        first = pr.az[s] > 0 ? "up" : "down";
        t_first = t_samples_[s];
        break;
      }
    probes.push_back({{"depth_m", pr.depth}, {"distance_m", pr.distance}, {"inside_target", pr.inside != 0},
                      {"peak_az_m_s2", pr.az.empty() ? 0.0 : pr.az[k]}, {"t_peak_az_s", pr.az.empty() ? 0.0 : t_samples_[k]},
                      {"peak_ar_m_s2", ar}, {"first_motion", first}, {"t_first_motion_s", t_first}});
  }
  out["probes"] = probes;
  // ---- peak vertical acceleration near 0.5 cm depth against distance / R_rim ----
  // The lattice layer nearest 0.5 cm depth: layer k starts at depth (k + 1/2) h; particles keep
  // their start positions to well within h/4 through the settling.
  const double layer = (std::max(0.0, double(std::lround(0.005 / h_ - 0.5))) + 0.5) * h_;
  std::vector<double> bin_peak;
  for (size_t i = 0; i < x0_.size() && i < peak_az_.size(); ++i) {
    if (std::abs(-x0_[i].z() - layer) > 0.25 * h_ || peak_az_[i] == 0.0) continue;
    const size_t b = size_t(std::hypot(x0_[i].x(), x0_[i].y()) / h_);
    if (b >= bin_peak.size()) bin_peak.resize(b + 1, 0.0);
    bin_peak[b] = std::max(bin_peak[b], std::abs(peak_az_[i]));
  }
  std::vector<double> xs, ys;
  nlohmann::json curve = nlohmann::json::array();
  const double Rw = (target_.shape == TargetShape::Box ? 0.5 * std::min(target_.size_x, target_.size_y) : target_.radius) -
                    wall_reach_ - 2.0 * h_;
  for (size_t b = 0; b < bin_peak.size(); ++b) {
    const double dist = (double(b) + 0.5) * h_;
    if (bin_peak[b] <= 0.0) continue;
    const double q = crater.rim_radius > 0 ? dist / crater.rim_radius : 0.0;
    curve.push_back({dist, q, bin_peak[b]});
    if (crater.found && dist >= crater.rim_radius && dist <= Rw) {
      xs.push_back(q);
      ys.push_back(bin_peak[b]);
    }
  }
  nlohmann::json pk = {{"depth_m", layer}, {"curve_columns", {"distance_m", "distance_over_R_rim", "peak_abs_az_m_s2"}},
                       {"curve", curve}};
  if (xs.size() >= 3) pk["fit"] = fitJson(analysis::fitPowerLaw(xs, ys));
  out["peak_vertical_acceleration"] = pk;
  // ---- pressure attenuation ----
  nlohmann::json att = {{"arrived", arrived_}, {"t_arrival_s", t_arrival_}, {"P0_pa", P0_}, {"c_s0_m_s", cs0_},
                        {"particles", att_l_.size()}};
  {
    std::vector<double> l, p;
    for (size_t i = 0; i < att_l_.size(); ++i)
      if (att_l_[i] > 1.0 && att_p_[i] > 0.0) {
        l.push_back(att_l_[i]);
        p.push_back(att_p_[i]);
      }
    putAttenuationFit(att, l, p);
  }
  out["attenuation"] = att;
  // ---- peak-pressure envelope ----
  // Beside the snapshot of MODEL.md 6 (which depends on the moment the "arrival" threshold
  // fires, and mixes the lithostatic pressure in): each particle's largest pressure rise above
  // its start, the most strongly shocked particle of each distance bin (width h, the way the
  // peak accelerations are binned), fitted to dP/P_0 = 10^B (l/r_p)^(-alpha) from 2 r_p (outside
  // the isobaric core) to 2h inside the wall. Independent of any threshold or snapshot time, so
  // it compares runs that differ in geometry or resolution like with like.
  {
    std::vector<double> bin_dp;
    for (size_t i = 0; i < x0_.size() && i < peak_dp_.size(); ++i) {
      if (peak_dp_[i] <= 0.0) continue;
      const size_t b = size_t(x0_[i].norm() / h_);
      if (b >= bin_dp.size()) bin_dp.resize(b + 1, 0.0);
      bin_dp[b] = std::max(bin_dp[b], peak_dp_[i]);
    }
    std::vector<double> l, p;
    nlohmann::json curve = nlohmann::json::array();
    for (size_t b = 0; b < bin_dp.size(); ++b) {
      if (bin_dp[b] <= 0.0) continue;
      const double dist = (double(b) + 0.5) * h_;
      curve.push_back({dist / r_p_, bin_dp[b] / P0_});
      if (dist >= 2.0 * r_p_ && dist <= Rw) {
        l.push_back(dist / r_p_);
        p.push_back(bin_dp[b] / P0_);
      }
    }
    nlohmann::json env = {{"curve_columns", {"l_over_rp", "peak_dP_over_P0"}}, {"curve", curve},
                          {"fit_range_l_over_rp", {2.0, Rw / r_p_}}};
    putAttenuationFit(env, l, p);
    out["peak_pressure"] = env;
  }
  // At h > r_p / 0.8 or so no particle comes within r_p of the impact point: the core is not
  // resolved, and no number is better than a zero.
  out["core_pressure"] = {{"resolved", core_seen_ != 0}, {"P0_pa", P0_}, {"c_s0_m_s", cs0_}};
  if (core_seen_) {
    out["core_pressure"]["peak_pa"] = core_peak_;
    out["core_pressure"]["peak_over_P0"] = core_peak_ / P0_;
    out["core_pressure"]["t_peak_s"] = core_peak_t_;
  }
  if (!dir.empty()) {
    std::ostringstream pc;
    pc.precision(9);
    pc << "t_s";
    for (const auto& pr : probes_) {
      char name[96];
      std::snprintf(name, sizeof name, ",az_d%.4g_r%.4g,ar_d%.4g_r%.4g", pr.depth, pr.distance, pr.depth, pr.distance);
      pc << name;
    }
    pc << '\n';
    for (size_t s = 0; s < t_samples_.size(); s += size_t(output_every_)) {
      pc << t_samples_[s];
      for (const auto& pr : probes_) pc << ',' << pr.az[s] << ',' << pr.ar[s];
      pc << '\n';
    }
    writeFileAtomic((fs::path(dir) / "probes.csv").string(), pc.str());
    std::ostringstream pa;
    pa.precision(9);
    pa << "x0_m,y0_m,z0_m,peak_az_m_s2\n";
    for (size_t i = 0; i < x0_.size() && i < peak_az_.size(); ++i)
      if (peak_az_[i] != 0.0) pa << x0_[i].x() << ',' << x0_[i].y() << ',' << x0_[i].z() << ',' << peak_az_[i] << '\n';
    writeFileAtomic((fs::path(dir) / "peak_acceleration.csv").string(), pa.str());
    std::ostringstream at;
    at.precision(9);
    at << "l_over_rp,P_over_P0\n";
    for (size_t i = 0; i < att_l_.size(); ++i) at << att_l_[i] << ',' << att_p_[i] << '\n';
    writeFileAtomic((fs::path(dir) / "attenuation.csv").string(), at.str());
  }
  return out;
}

void ImpactDiagnostics::save(BinaryWriter& w) const {
  w.put(uint64_t(probes_.size()));
  for (const auto& p : probes_) {
    w.put(p.depth);
    w.put(p.distance);
    w.put(p.az);
    w.put(p.ar);
    w.put(p.inside);
  }
  w.put(t_samples_); w.put(next_sample_); w.put(x0_); w.put(p0_); w.put(peak_az_);
  w.put(core_peak_); w.put(core_peak_t_); w.put(core_seen_); w.put(arrived_); w.put(t_arrival_); w.put(att_l_); w.put(att_p_);
  w.put(peak_dp_);
}

void ImpactDiagnostics::load(BinaryReader& r) {
  uint64_t n = 0;
  r.get(n);
  if (n > 100000) throw std::runtime_error("checkpoint: corrupt probe count");
  probes_.resize(n);
  for (auto& p : probes_) {
    r.get(p.depth);
    r.get(p.distance);
    r.get(p.az);
    r.get(p.ar);
    r.get(p.inside);
  }
  r.get(t_samples_); r.get(next_sample_); r.get(x0_); r.get(p0_); r.get(peak_az_);
  r.get(core_peak_); r.get(core_peak_t_); r.get(core_seen_); r.get(arrived_); r.get(t_arrival_); r.get(att_l_); r.get(att_p_);
  r.get(peak_dp_);
}

}  // namespace crater
