#include "measure/diagnostics.hpp"

#include <algorithm>

#include "scene/setup.hpp"

namespace crater {

void ImpactDiagnostics::configure(const Scene& s, const Material& target, const RateEvaluator& ev) {
  enabled_ = s.geometry == Geometry::ThreeD || s.geometry == Geometry::RZ;
  h_ = s.h;
  const double r_p = s.projectile.present ? s.projectile.radius : 0.005;
  const auto& g = target.granular;
  // P_0 = rho_0 g r_p (docs/model.md 6); c_s0 is taken as V_p at P_0.
  P0_ = std::max(g.rho0() * s.gravity * r_p, 1e-12);
  cs0_ = g.vp(P0_);
  const double wall = wallThickness(s);
  // The fits stop 2h inside the wall.
  const TargetSpec& T = s.target;
  fit_limit_ = (T.shape == TargetShape::Box ? 0.5 * std::min(T.size_x, T.size_y) : T.radius) - wall - 2.0 * s.h;
  probes_.configure(s, ev.kernel(), cs0_);
  peak_acceleration_.configure(s.h, s.diagnostics.accelerometer_bandwidth);
  attenuation_.configure(s, P0_, wall);
  core_ = CorePressure(r_p);
}

void ImpactDiagnostics::start(const Particles& P, const RateEvaluator& ev) {
  strike_.x0 = P.x;
  EosState eos;
  ev.computeEos(P, eos);
  strike_.p0 = eos.p;
  probes_.start();
  peak_acceleration_.start(strike_);
  attenuation_.start(P.size());
  core_.start();
}

void ImpactDiagnostics::afterStep(double t, const Particles& P, const Rates& r, const RateEvaluator& ev) {
  if (!enabled_) return;
  peak_acceleration_.afterStep(t, P, r);
  probes_.afterStep(t, P, r);
  core_.afterStep(t, P, ev.materials());
  attenuation_.afterStep(t, P, ev.materials(), strike_);
}

void ImpactDiagnostics::afterParticleSteps(double t, const Particles& P, const Rates& r, const RateEvaluator& ev,
                                           const std::vector<uint32_t>& finished) {
  if (!enabled_) return;
  peak_acceleration_.afterStep(t, P, r, &finished);
  core_.afterStep(t, P, ev.materials(), &finished);
  attenuation_.updatePeaks(P, ev.materials(), strike_, &finished);
}

DiagnosticsResult ImpactDiagnostics::finish(const CraterMetrics& crater) const {
  DiagnosticsResult d;
  d.P0 = P0_;
  d.cs0 = cs0_;
  if (!enabled_) return d;
  d.probes = probes_.summary();
  d.peak_acceleration = peak_acceleration_.finish(crater, strike_, fit_limit_);
  d.attenuation = attenuation_.attenuation();
  d.peak_pressure = attenuation_.peakPressure(strike_, fit_limit_);
  d.core = core_.result();
  return d;
}

std::vector<std::pair<std::string, CsvTable>> ImpactDiagnostics::tables() const {
  if (!enabled_) return {};
  return {{"probes.csv", probes_.table()},
          {"peak_acceleration.csv", peak_acceleration_.table(strike_)},
          {"attenuation.csv", attenuation_.table()}};
}

void ImpactDiagnostics::save(BinaryWriter& w) const {
  probes_.save(w);
  strike_.save(w);
  peak_acceleration_.save(w);
  core_.save(w);
  attenuation_.save(w);
}

void ImpactDiagnostics::load(BinaryReader& r) {
  probes_.load(r);
  strike_.load(r);
  peak_acceleration_.load(r);
  core_.load(r);
  attenuation_.load(r);
}

}  // namespace crater
