#include "materials/planar_impact.hpp"

#include <cmath>
#include <stdexcept>

namespace crater {

namespace {

/// Root of an increasing function on (lo, hi) by bisection to round-off.
template <class F>
double bisect(F f, double lo, double hi) {
  for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

ShockState uniaxialState(const Material& m, double x, double kappa) {
  ShockState s;
  s.compression = x;
  // Continuity carries the kernel moment: d ln rho = kappa d ln x (the kinematic compression).
  s.density = m.referenceDensity() * std::pow(x, kappa);
  s.pressure = m.pressure(s.density);
  // The Hooke rate with the corrected strain rate: dS_zz = (4/3) G d ln x (docs/model.md
  // 1). The yield return caps sqrt(J2) = (sqrt(3)/2) |S_zz| at Y(p) (docs/model.md 2).
  double elastic = 0.0;
  if (m.kind == MaterialKind::Granular) {
    // G = g K and dp = kappa K d ln x, so the elastic path gives (4/3) g p / kappa; the cap
    // grows with p too, so the deviatoric stress is the smaller of the two at every pressure.
    elastic = 4.0 / 3.0 * m.granular.shear_to_bulk() * s.pressure / kappa;
  } else {
    elastic = 4.0 / 3.0 * m.elastic.G * std::log(x);
  }
  const double cap = 2.0 / std::sqrt(3.0) * m.yieldStrength(s.pressure);
  s.yielded = elastic > cap;
  s.deviatoric = s.yielded ? cap : elastic;
  s.stress = s.pressure + s.deviatoric;
  return s;
}

ShockState shockForJump(const Material& m, double du, double kappa) {
  if (!(du > 0.0)) return uniaxialState(m, 1.0, kappa);
  const double rho = m.referenceDensity();
  // Mass: rho_ref Us = rho_ref x (Us - du); momentum: kappa stress = rho_ref Us du (the pair
  // sums transmit kappa times the stress across a plane).
  auto excess = [&](double x) { return kappa * uniaxialState(m, x, kappa).stress * (1.0 - 1.0 / x) - rho * du * du; };
  double hi = 1.01;
  while (excess(hi) <= 0.0) {
    hi = 1.0 + 2.0 * (hi - 1.0);
    if (hi > 100.0) throw std::runtime_error("planar impact: no shock state below 100-fold compression");
  }
  const double x = bisect(excess, 1.0, hi);
  ShockState s = uniaxialState(m, x, kappa);
  s.particle_velocity = du;
  s.shock_speed = du / (1.0 - 1.0 / x);
  return s;
}

PlanarImpactSolution planarImpact(const Material& projectile, const Material& target, double speed, double kappa) {
  PlanarImpactSolution sol;
  sol.speed = speed;
  sol.kappa = kappa;
  // The contact moves at u: the target is shocked by u, the projectile by speed - u; their
  // stresses balance there.
  auto mismatch = [&](double u) {
    return shockForJump(target, u, kappa).stress - shockForJump(projectile, speed - u, kappa).stress;
  };
  const double u = bisect(mismatch, 0.0, speed);
  sol.target = shockForJump(target, u, kappa);
  sol.projectile = shockForJump(projectile, speed - u, kappa);
  sol.single_shock_exact = !(projectile.kind == MaterialKind::Elastic && sol.projectile.yielded);
  return sol;
}

}  // namespace crater
