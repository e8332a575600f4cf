#pragma once
/// @file energy.hpp
/// @brief The energy budget: kinetic, internal, gravitational and the work absorbed by the
/// fixed container wall (the internal-energy change of its particles). Summed serially in
/// particle order, so it is the same for every thread count.
#include "particles.hpp"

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
    if (P.body[i] == kProjectile) e.projectile_kinetic += ke;
    e.internal += m * P.u[i];
    e.viscous_heat += m * P.u_viscous[i];
    e.deviatoric_work += m * P.u_deviatoric[i];
    e.gravitational += m * g * P.x[i].z();
  }
  e.boundary_work = wall - wall_internal0;
  return e;
}

}  // namespace crater
