#pragma once
/// @file lattice.hpp
/// @brief The start lattice of a scene: the cubic lattice of spacing h that the target and the
/// projectile are cut from (setup.cpp builds it, particle_count.cpp counts it without building).
#include <vector>

#include "scene/scene.hpp"

namespace crater {

/// The lattice coordinates (k + 1/2) h, k in [first, last], that cover [-half, half] (or
/// [0, half] on a symmetry plane or the r-z axis): a contiguous index range, so that a count
/// needs no list.
struct LatticeAxis {
  long first = 0, last = -1;
  double h = 1.0;
  double at(long k) const { return (double(k) + 0.5) * h; }
  long size() const { return last - first + 1; }
};
LatticeAxis latticeAxis(double half, double h, bool positive_only);
/// The coordinates of an axis as a list (for building).
std::vector<double> latticeCoordinates(const LatticeAxis& a);

/// Where a lattice point of the target lies.
struct Placement {
  bool inside = false, fixed = false;
};
/// `T.shell` is the wall thickness actually used (setup.hpp: wallThickness).
Placement classify(const TargetSpec& T, double x, double y, double z);

/// A slip floor's plane ("walls": "slip_floor"): z of the lattice face half a spacing below the
/// target's lowest layer [m]. `T.shell` as in classify.
double slipFloorZ(const TargetSpec& T, double h);

/// The target's horizontal half-widths and depth.
/// How far from the axis the target reaches: its radius, or a wider floor's (target.floor_radius).
double targetReach(const TargetSpec& T);
double targetHalfX(const TargetSpec& T);
double targetHalfY(const TargetSpec& T);
double targetDepth(const TargetSpec& T);

/// A lattice point of layer k (centre (k + 1/2) h above the projectile's lowest face) inside
/// the projectile body.
bool insideProjectile(const ProjectileSpec& p, double x, double y, long k, double h);
/// The projectile's layer count: layers k with (k + 1/2) h within its height (at least one).
long projectileLayers(const ProjectileSpec& p, double h);

}  // namespace crater
