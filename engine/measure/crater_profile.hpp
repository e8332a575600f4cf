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
};

struct CraterMetrics {
  double rim_radius = 0.0;   ///< R_rim [m]
  double depth = 0.0;        ///< d_c: rim top down to the lowest floor point [m]
  double rim_height = 0.0;   ///< rim top above the pre-impact level [m]
  double floor_z = 0.0;      ///< lowest floor point relative to the pre-impact level [m]
  bool found = false;        ///< a rim above the pre-impact level exists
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
