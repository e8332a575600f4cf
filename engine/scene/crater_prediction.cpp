#include "scene/crater_prediction.hpp"

#include <cmath>

#include "pi_scaling.hpp"

namespace crater {

CraterPrediction predictCrater(const Scene& s) {
  CraterPrediction p;
  const Material tm = s.targetMaterial();
  if (!s.projectile.present) { p.why_unknown = "no projectile"; return p; }
  if (!tm.crater_scaling.known) {
    p.why_unknown = "materials." + tm.name + " has no crater_scaling (a, C0)";
    return p;
  }
  if (s.gravity <= 0.0) { p.why_unknown = "gravity = 0: the gravity-regime scaling does not apply"; return p; }
  if (s.projectile.speed <= 0.0) { p.why_unknown = "projectile.speed = 0"; return p; }
  const Material pm = s.projectileMaterial();
  p.a = tm.crater_scaling.a;
  p.C0 = tm.crater_scaling.C0;
  p.source = tm.crater_scaling.source;
  const analysis::ScalingExponents e = analysis::scalingExponents(p.a);  // nu = 1/3
  p.mu = e.mu;
  p.b = e.b;
  p.rho_t = tm.referenceDensity();
  const double rho_p = pm.referenceDensity();
  p.m_p = rho_p * s.projectile.volume();
  p.pi_2 = s.gravity * s.projectile.radius / (s.projectile.speed * s.projectile.speed);
  p.pi_4 = p.rho_t / rho_p;
  const double pi_R = p.C0 * std::pow(p.pi_2, p.a) * std::pow(p.pi_4, p.b);
  p.radius = pi_R * std::cbrt(p.m_p / p.rho_t);
  p.known = true;
  return p;
}

double autoTargetRadius(const CraterPrediction& p) {
  return std::ceil(kTargetOverCrater * p.radius / 0.005 - 1e-9) * 0.005;
}

}  // namespace crater
