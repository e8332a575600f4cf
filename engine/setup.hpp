#pragma once
/// @file setup.hpp
/// @brief Particles of a scene: the target lattice in its lithostatic state (MODEL.md section 5),
/// the container wall, the projectile, and the solver settings the scene implies.
#include "particles.hpp"
#include "scene.hpp"
#include "solver_config.hpp"

namespace crater {

/// Material table index of the target and projectile.
constexpr uint8_t kTargetMaterial = 0, kProjectileMaterial = 1;

/// Target particles at rest, density from inverting P(rho) at the lithostatic pressure
/// rho_0 g d (MODEL.md 5); particles of the container wall are flagged fixed.
void buildTarget(const Scene& s, const Material& m, Particles& P);
/// Projectile particles, lower face one spacing above the target's top layer, moving at the
/// scene's speed and angle. Returns the number of particles added.
size_t buildProjectile(const Scene& s, const Material& m, Particles& P);
/// Solver settings of a scene (ghost planes, sound-speed floor, viscosity, time step).
SolverConfig solverConfigFor(const Scene& s, const Material& target);

}  // namespace crater
