#pragma once
/// @file graded_lattice.hpp
/// @brief The start lattice of a graded r-z target (docs/model.md 1c): the square lattice of
/// spacing h within resolution.graded_radius of the impact point, then quarter-circle shells
/// about that point whose spacing grows by resolution.grading_ratio per shell up to
/// resolution.h_far. A shell's rings are evenly spaced in angle, so each owns an exact share of
/// the shell's area; the waves from the impact cross the shells head-on. With a contact zone
/// (resolution.contact_h), the square lattice of contact_h within contact_radius, shells growing
/// from it to h, and the square lattice of h beyond them.
#include <vector>

#include "scene/scene.hpp"

namespace crater {

/// One ring of the graded lattice, before the target's shape cuts it.
struct GradedPoint {
  double r, z;      ///< position (r >= 0, z <= 0)
  double area;      ///< the ring's share of the half plane [m^2]: its mass is 2 pi r rho area
  double spacing;   ///< the particle's smoothing length: h inside, on the shells their spacing
};

/// The spacings of the shells from the graded radius out to `extent`: s_k = min(h q^(k+1),
/// h_far), the last one ending where the wall begins, then the wall (the last `wall` of the
/// radius) in layers of about h, at least two. The r-z and the 3d lattice share them.
std::vector<double> gradedShellSpacings(const Scene& s, double extent, double wall);

/// The contact zone's shells (Scene::contactZone): from contact_radius outward, s_k =
/// min(contact_h q^(k+1), h), up to and including the first of spacing h.
std::vector<double> contactShellSpacings(const Scene& s);
/// Where they end: the square lattice of h begins beyond it (contact_radius without a zone).
double contactZoneOuterRadius(const Scene& s);

/// The graded lattice's points within `extent` of the impact point (r, z) = (0, 0), in build
/// order: the square lattice row by row from the surface down, then the shells outward; the
/// last `wall` of the radius (the hemisphere's container) in at least two layers.
std::vector<GradedPoint> gradedPoints(const Scene& s, double extent, double wall = 0.0);

}  // namespace crater
