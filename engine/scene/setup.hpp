#pragma once
/// @file setup.hpp
/// @brief Particles of a scene: the target lattice in its lithostatic state (docs/model.md section 5),
/// the container wall, the projectile, and the solver settings the scene implies.
#include "sph/particles.hpp"
#include "scene/scene.hpp"
#include "sph/solver_config.hpp"

namespace crater {

/// Material table index of the target and projectile.
constexpr uint8_t kTargetMaterial = 0, kProjectileMaterial = 1;

/// Thickness of the fixed wall: the scene's shell (docs/model.md 5: 0.5 cm), but never less than one
/// lattice spacing. A thinner shell leaves gaps between wall particles that sand leaks through
/// (measured: 9-10 of 481 particles in 3 ms at h = 0.773 cm, 1000 m/s; none with one spacing).
double wallThickness(const Scene& s);
/// Target particles at rest, density from inverting P(rho) at the lithostatic pressure
/// rho_0 g d (docs/model.md 5); particles within wallThickness() of the container are flagged fixed.
void buildTarget(const Scene& s, const Material& m, Particles& P);
/// Projectile particles, lower face one spacing above the target's top layer, moving at the
/// scene's speed and angle. Returns the number of particles added.
size_t buildProjectile(const Scene& s, const Material& m, Particles& P);
/// True when a point below the free surface lies beyond the container (through its wall or
/// floor): a particle there has leaked out, which a stable run never shows. Open sides of a
/// floor-only or periodic target are not a wall.
bool outsideContainer(const TargetSpec& T, const Vec3& x);
/// Solver settings of a scene (ghost planes, sound-speed floor, viscosity, time step).
SolverConfig solverConfigFor(const Scene& s, const Material& target);

}  // namespace crater
