#pragma once
/// @file planar_impact.hpp
/// @brief The exact solution of a planar impact of a slab on a half-space of another material,
/// both at rest at their reference density (no gravity): one shock into each body, matched at
/// the contact (equal longitudinal stress, equal velocity). The stress of each law in uniaxial
/// strain follows the model's own stress path (docs/model.md 9): pressure from
/// the equation of state, the deviatoric part from the Hooke rate with the yield return.
///
/// `kappa` is the gradient moment of a truncated SPH kernel (1 for the exact solution): the
/// pair sums of continuity and momentum carry it, the corrected strain rate does not. With it
/// the same jump conditions give what a steady SPH shock must reach on a lattice whose kernel
/// moment is kappa (at the default 2h cut-off kappa = 0.849, the P-wave's slowing).
#include "materials/material.hpp"

namespace crater {

/// The state behind one shock, in the shocked body's rest frame before the impact.
struct ShockState {
  double compression = 1.0;     ///< kinematic rho / rho_ref (what the particle spacing shows)
  double density = 0.0;         ///< density of the equation of state (continuity) [kg/m^3]
  double pressure = 0.0;        ///< [Pa]
  double deviatoric = 0.0;      ///< |S_zz| [Pa]
  double stress = 0.0;          ///< longitudinal compressive stress p + |S_zz| [Pa]
  double particle_velocity = 0.0;  ///< velocity jump across the shock [m/s]
  double shock_speed = 0.0;     ///< [m/s]
  bool yielded = false;         ///< the deviatoric stress sits on the yield surface
};

struct PlanarImpactSolution {
  double speed = 0.0;           ///< impact speed [m/s]
  double kappa = 1.0;
  ShockState target, projectile;
  /// A single shock is the exact solution in the projectile only while it stays elastic (a
  /// yielding linear-elastic slab splits into an elastic precursor and a plastic wave).
  bool single_shock_exact = true;
};

/// Longitudinal compressive stress of `m` in uniaxial strain at kinematic compression x (from
/// its reference state at rest), with the state behind it.
ShockState uniaxialState(const Material& m, double x, double kappa = 1.0);
/// The shock in `m` whose velocity jump is `du` [m/s].
ShockState shockForJump(const Material& m, double du, double kappa = 1.0);
/// A `projectile` slab striking a `target` half-space at `speed`.
PlanarImpactSolution planarImpact(const Material& projectile, const Material& target, double speed,
                                  double kappa = 1.0);

}  // namespace crater
