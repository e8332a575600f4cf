#pragma once
/// @file vtk_writer.hpp
/// @brief Particle snapshots as VTK XML unstructured grids (.vtu), which ParaView opens.
#include <string>

#include "sph/particles.hpp"
#include "sph/rates.hpp"

namespace crater {

void writeVtu(const std::string& file, const Particles& P, const EosState& eos, double t);

}  // namespace crater
