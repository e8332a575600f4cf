#pragma once
/// @file crater_profile.hpp
/// @brief Crater measurement, docs/model.md section 6: the surface profile z_s(r) of target material
/// (airborne particles excluded), rim radius R_rim, depth d_c and rim height.
#include <vector>

#include "sph/particles.hpp"

namespace crater {

struct SurfaceProfile {
  double bin = 0.0;               ///< radial bin width [m]
  std::vector<double> r;          ///< bin centres [m]
  std::vector<double> z;          ///< surface height, NaN where a bin holds no grounded particle
  /// The farthest grounded particle's distance from the axis in each bin (0 where none) [m]:
  /// the deposit's edge within its last bin (column_collapse.cpp). Empty when not measured.
  std::vector<double> reach;
};

/// The crest and the floor are read off local least-squares parabolas through the profile
/// (measureCrater), not off single bins: a bin's height moves by a particle spacing when one
/// particle lands on it, and the highest bin then jumps between neighbouring crests. The crest
/// is sought within 1.6 apparent radii (crater_profile.cpp, kRimReach), inside the landed
/// ejecta's ridges.
struct CraterMetrics {
  double rim_radius = 0.0;   ///< R_rim: the vertex of the parabola fitted to the rim crest [m]
  double depth = 0.0;        ///< d_c: rim top down to the floor's fitted lowest point [m]
  double rim_height = 0.0;   ///< rim top above the pre-impact level [m]
  double floor_z = 0.0;      ///< the floor's lowest point relative to the pre-impact level [m]
  bool found = false;        ///< a rim above the pre-impact level exists
  /// Standard errors of R_rim and d_c from the fits' residuals (one run's surface noise; the
  /// scatter between runs is the replicates').
  double rim_radius_se = 0.0, depth_se = 0.0;  ///< [m]
  /// The crest's curvature is resolved (its parabola opens downward by more than twice its
  /// standard error, with the vertex inside the window). When not, the crest is too flat to
  /// locate: R_rim is the smoothed surface's highest point and rim_radius_se the window's spread.
  bool rim_located = false;
  double fit_window = 0.0;   ///< half-width of the fits' window: max(2 h, 0.2 x apparent radius) [m]
  /// The crest and depth read off the highest single bin (the measure before the fits), kept
  /// to compare.
  double rim_radius_bin = 0.0, depth_bin = 0.0;  ///< [m]
  /// The apparent crater (the cavity below the pre-impact level): its radius, where the profile
  /// first rises back to the level going out from the centre, and its volume 2 pi int r (level -
  /// z_s) dr inside that radius, over the whole circle (a quarter target's profile stands for
  /// the full crater). Both are integrals of the profile, so they do not jump by a bin when one
  /// landed ring or column becomes the rim crest. For an oblique impact they are those of the
  /// azimuthal median profile.
  double apparent_radius = 0.0;  ///< [m]
  double apparent_volume = 0.0;  ///< [m^3]
  bool apparent_found = false;   ///< the centre lies below the level and the profile rises back to it
};

struct ProfileOptions {
  double bin = 0.0;            ///< radial bin width (h)
  double r_max = 0.0;          ///< profile extent
  int min_neighbours = 0;      ///< fewer neighbours: airborne
  double max_gap = 0.0;        ///< a particle above a vertical gap larger than this is airborne
  bool rings = false;          ///< rz: particles are rings at r = x, one column per radial bin
  /// The interpolated free surface (the impact's crater): a column's top is where the target's
  /// SPH colour field sum_j h^D W(x - x_j) falls to half its value inside the lattice, found
  /// along the column's axis, instead of its highest particle. It moves continuously with the
  /// particles (a grain landing on a column raises it by a part of h, not by h), and a lone
  /// grain resting above the surface, whose own colour is W(0) h^D = 0.32 (rz) or 0.18 (3d),
  /// does not raise it. 0: the highest particle (the column collapse's deposit).
  double support = 0.0;        ///< kernel cut-off in units of h of the colour field; 0: off
  bool mirror_x = false, mirror_y = false;  ///< 3d: mirror planes x = 0, y = 0 (their images count)
};

/// Plan view of the crater (3d): the cells of an h-wide horizontal grid whose surface lies more
/// than h/2 below the pre-impact level, and their extents along x (downrange of an oblique
/// impact) and y (crossrange). Mirror planes at x = 0 or y = 0 double the extent across them.
struct CraterPlanform {
  double downrange = 0.0, crossrange = 0.0;  ///< full extents [m]
  double x_min = 0.0, x_max = 0.0;           ///< downrange limits relative to the impact point [m]
  double y_max = 0.0;                        ///< crossrange half-extent [m]
  int cells = 0;
  bool found = false;
};
CraterPlanform measurePlanform(const Particles& P, const std::vector<int>& neighbours, const ProfileOptions& o,
                               double level, bool mirror_x, bool mirror_y);

/// The surface of the target (non-fixed target particles) as a function of horizontal distance:
/// per radial bin, the median of the tops of the columns centred in it.
SurfaceProfile surfaceProfile(const Particles& P, const std::vector<int>& neighbours, const ProfileOptions& o);
/// Rim and depth of the final profile relative to the pre-impact profile.
CraterMetrics measureCrater(const SurfaceProfile& initial, const SurfaceProfile& final_profile);

}  // namespace crater
