#pragma once
/// @file strike_state.hpp
/// @brief What the recorders know of the struck state at t = 0: each particle's start position
/// and pressure (particles keep their index through a run).
#include <vector>

#include "sph/particles.hpp"
#include "util/binary_io.hpp"

namespace crater {

struct StrikeState {
  std::vector<Vec3> x0;    ///< start positions
  std::vector<double> p0;  ///< start pressures [Pa]
  void save(BinaryWriter& w) const { w.put(x0); w.put(p0); }
  void load(BinaryReader& r) { r.get(x0); r.get(p0); }
};

/// True for the particles the recorders watch: moving target particles.
inline bool movingTarget(const Particles& P, size_t i) { return P.body[i] == kTarget && !P.fixed[i]; }

}  // namespace crater
