#pragma once
/// @file column_collapse.hpp
/// @brief The granular column collapse (docs/convergence.md, column collapse): a sand column of
/// radius R0 and height H0 released on a rigid floor, no projectile. Its deposit's runout
/// (R_final - R0) / R0 and final height H_final / R0, the time it takes to come to rest, and the
/// energy error over the potential energy the collapse released.
#include <vector>

#include "measure/crater_profile.hpp"
#include "measure/energy.hpp"

namespace crater {

/// The sand on the floor seen in a surface profile.
struct DepositShape {
  bool found = false;
  /// The edge of the run of sand-holding bins that starts at the axis, single empty bins allowed
  /// (grains beyond two empty bins have left the heap): the farthest grounded particle of its
  /// last bin plus half a spacing [m].
  double radius = 0.0;
  /// The highest surface of the heap above the floor's top: a top particle's centre plus h/2 [m].
  double height = 0.0;
};
DepositShape depositShape(const SurfaceProfile& p, double floor_top);

struct ColumnCollapseResult {
  DepositShape initial, final_shape;
  double aspect_ratio = 0.0;     ///< H0 / R0
  double runout = 0.0;           ///< (R_final - R0) / R0
  double final_height = 0.0;     ///< H_final / R0
  /// The sand's kinetic energy: its peak over the run, and at the end over the peak.
  double kinetic_peak_J = 0.0, kinetic_end_over_peak = 0.0;
  /// At rest: the kinetic energy below kRestFraction of its peak from this record to the end
  /// (NaN, at_rest false, when the last record is above it).
  double rest_time_s = 0.0;
  bool at_rest = false;
  /// max |E(t) - E(0)| over the potential energy released, E_grav(0) - E_grav(end).
  double energy_error = 0.0;
  static constexpr double kRestFraction = 0.01;
};

/// From the profiles at the release and at the end (their bins h wide) and the energy records.
ColumnCollapseResult columnCollapse(const SurfaceProfile& initial, const SurfaceProfile& fin, double floor_top,
                                    const std::vector<EnergyBudget>& records);

}  // namespace crater
