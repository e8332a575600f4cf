#pragma once
/// @file particle_count.hpp
/// @brief How many particles a scene makes and what they will need, by arithmetic on the
/// lattice, before anything is allocated: `crater plan` and `crater run` (the resource guard)
/// use it. Exact (row by row, the same membership tests as setup.cpp) up to 2e9 lattice
/// points; beyond, estimated from the volumes.
#include <cstddef>
#include <string>

#include "scene/scene.hpp"

namespace crater {

struct ParticleCount {
  double total = 0, target = 0, wall = 0, projectile = 0;
  /// Particle steps per step of the fine lattice, with individual time steps: each particle
  /// counts 2^-k, its Courant step being 2^k fine steps (k = floor(log2(spacing / h)), as the
  /// step bins round it). It equals `total` on a uniform lattice; a graded target's coarse
  /// shells count less.
  double stepped = 0;
  bool exact = true;       ///< false: estimated from the volumes (too many to count)
  double bytes = 0;        ///< memory the run will take, estimated [bytes]
};
ParticleCount countParticles(const Scene& s);

/// The largest particle count a run may have: run.max_particles when given, else what half of
/// this machine's memory holds at the scene's bytes per particle.
double particleLimit(const Scene& s, const ParticleCount& c);
/// The guard's verdict: "" when the scene fits, else the one-line refusal with the estimate and
/// the option that allows it.
std::string resourceProblem(const Scene& s);

}  // namespace crater
