#pragma once
/// @file graded_lattice_3d.hpp
/// @brief The start lattice of a graded 3d target (docs/model.md 1c), the counterpart of the
/// r-z one (graded_lattice.hpp): the cubic lattice of spacing h within resolution.graded_radius
/// of the impact point, then hemispherical shells about that point whose spacing grows by
/// resolution.grading_ratio per shell up to resolution.h_far. A shell is cut into bands of
/// equal depth angle, a band into cells of equal azimuth, each cell owning its exact share of
/// the shell's volume; the scene's mirror planes (symmetry.x, symmetry.y) bound the azimuth.
#include <vector>

#include "scene/scene.hpp"

namespace crater {

/// One particle of the graded 3d lattice, before the target's shape cuts it.
struct GradedPoint3d {
  double x, y, z;   ///< position (z <= 0; x >= 0 on the plane x = 0, y >= 0 on y = 0)
  double volume;    ///< its share of the target [m^3]: its mass is rho volume
  double spacing;   ///< its smoothing length: h inside, on the shells their spacing
};

/// The points within `extent` of the impact point, in build order: the cubic lattice layer by
/// layer from the surface down, then the shells outward, the last `wall` of the radius (the
/// hemisphere's container) in at least two layers.
std::vector<GradedPoint3d> gradedPoints3d(const Scene& s, double extent, double wall = 0.0);

}  // namespace crater
