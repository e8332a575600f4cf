#pragma once
/// @file energy.hpp
/// @brief The energy budget: kinetic, internal, gravitational and the work absorbed by the
/// fixed container wall (the internal-energy change of its particles). Summed serially in
/// particle order, so it is the same for every thread count.
#include <cmath>
#include <vector>

#include "materials/material.hpp"
#include "sph/particles.hpp"

namespace crater {

struct EnergyBudget {
  double t = 0.0;
  double kinetic = 0.0;
  double internal = 0.0;       ///< moving particles
  double gravitational = 0.0;  ///< moving particles, relative to z = 0
  double boundary_work = 0.0;  ///< internal energy taken up by the wall since the start
  double projectile_kinetic = 0.0;  ///< the projectile's part of `kinetic` (what it has not yet given the target)
  /// The parts of `internal` done by the artificial viscosity and by the deviatoric stress
  /// (Particles::u_viscous, u_deviatoric); the rest of it is pressure work.
  double viscous_heat = 0.0, deviatoric_work = 0.0;
  /// The projectile's part of `viscous_heat`: half the heat of its contact pairs and all of its
  /// own ringing (docs/validation.md, the energy budget against h).
  double projectile_viscous_heat = 0.0;
  double total() const { return kinetic + internal + gravitational + boundary_work; }
};

/// `wall_internal0`: the wall's internal energy at the start (subtracted).
inline EnergyBudget energyBudget(const Particles& P, double g, double t, double wall_internal0) {
  EnergyBudget e;
  e.t = t;
  double wall = 0.0;
  for (size_t i = 0; i < P.size(); ++i) {
    const double m = P.mass[i];
    if (P.fixed[i]) { wall += m * P.u[i]; continue; }
    const double ke = 0.5 * m * P.v[i].squaredNorm();
    e.kinetic += ke;
    if (P.body[i] == kProjectile) {
      e.projectile_kinetic += ke;
      e.projectile_viscous_heat += m * P.u_viscous[i];
    }
    e.internal += m * P.u[i];
    e.viscous_heat += m * P.u_viscous[i];
    e.deviatoric_work += m * P.u_deviatoric[i];
    e.gravitational += m * g * P.x[i].z();
  }
  e.boundary_work = wall - wall_internal0;
  return e;
}

/// Elastic energy per unit mass stored in a state of density rho and deviatoric stress S,
/// relative to the unstressed material: the volumetric part, the integral of p / rho^2 d rho
/// from the reference density (docs/model.md 3 and 4), plus S : S / (4 G rho) for the shear. The
/// granular law's integral by 8-point Gauss-Legendre on [rho_0, rho] (its integrand grows as
/// (rho - rho_0)^(3/2), so that rule is within 1e-5 of it); the linear-elastic one in closed form.
inline double storedElasticEnergyPerMass(const Material& mat, double rho, const Mat3& S) {
  double e = 0.0, G = 0.0;
  if (mat.kind == MaterialKind::Granular) {
    const WaltonGranular& g = mat.granular;
    const double r0 = g.rho0();
    if (rho > r0) {
      static const double xg[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
      static const double wg[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
      const double mid = 0.5 * (rho + r0), half = 0.5 * (rho - r0);
      for (int k = 0; k < 4; ++k)
        for (const double sgn : {-1.0, 1.0}) {
          const double r = mid + sgn * half * xg[k];
          e += wg[k] * half * g.pressure(r) / (r * r);
        }
    }
    G = g.shear_modulus(g.pressure(rho), rho);
  } else {
    const LinearElastic& l = mat.elastic;
    e = l.K * (std::log(rho / l.rho_ref) / l.rho_ref + 1.0 / rho - 1.0 / l.rho_ref);
    G = l.G;
  }
  if (G > 0.0) e += (S.array() * S.array()).sum() / (4.0 * G * rho);
  return e;
}

/// The elastic energy stored in the moving particles [J], summed in particle order. At the
/// strike it is what the lithostatic start holds beyond the budget's zero (u = 0 after the
/// settling): the one store, besides the impact and gravity, that motion may draw on.
inline double storedElasticEnergy(const Particles& P, const std::vector<Material>& materials) {
  double e = 0.0;
  for (size_t i = 0; i < P.size(); ++i)
    if (!P.fixed[i]) e += P.mass[i] * storedElasticEnergyPerMass(materials[P.material[i]], P.rho[i], P.S[i]);
  return e;
}

}  // namespace crater
