#pragma once
/// @file crater_history.hpp
/// @brief The crater as it forms (crater_history.csv): R_rim, d_c, rim height and the target's
/// kinetic energy (and the escaped particles' share of it) every end_time / 100, and the
/// automatic end's rule on them (run.auto_end).
#include <vector>

#include "measure/crater_profile.hpp"
#include "util/binary_io.hpp"
#include "util/csv_table.hpp"

namespace crater {

/// One check of the forming crater.
struct CraterSample {
  double t = 0.0;
  double rim_radius = 0.0, depth = 0.0, rim_height = 0.0;  ///< [m]; 0 while no rim is found
  double rim_found = 0.0;                                  ///< 1 or 0 (a double: no padding in checkpoints)
  double kinetic_fraction = 0.0;  ///< target kinetic energy / impact energy
  /// The part of it in particles outside the container: ejecta that flew over the wall fall on
  /// without a floor, so theirs grows as (g t)^2 however still the bed is.
  double escaped_kinetic_fraction = 0.0;
  double apparent_radius = 0.0, apparent_volume = 0.0;  ///< [m], [m^3]; 0 while none
  double rim_radius_se = 0.0, rim_located = 0.0;        ///< the fit's error [m]; 1 or 0
  double rim_radius_bin = 0.0, depth_bin = 0.0;         ///< the single-bin measure [m]
  /// The bed's own kinetic energy: the target's without the escaped particles.
  double bedKinetic() const { return kinetic_fraction - escaped_kinetic_fraction; }
};

/// The automatic end, on quantities that converge: the run stops once the apparent crater's
/// radius and volume and the fitted rim's radius and depth (crater_profile.hpp) have each stayed
/// within their tolerance of their values at the start of a window of kStableChecks checks (a
/// tenth of end_time), and the bed's kinetic energy (the escaped ejecta's left out) is below
/// kKineticFraction of the impact energy. The apparent crater settles first (the reference rz
/// scene's from about 45 ms), the rim while the landed ejecta slump (to about 90 ms): the rim's
/// tolerance keeps the run going until both hold. Tolerances are fractions of the crater, not of
/// h, so that the stop does not move with the resolution. The single-bin rim of the earlier
/// rule jumped between crests and restarted its window (stops 93 ms to 0.3 s for identical
/// scenes). (Elastic ringing in the container keeps a few percent of the impact energy moving
/// long after the crater is done: measured 2.5% at 0.3 s in the 6 cm quick target, so a
/// stricter energy test never ends.)
struct AutoEndRule {
  static constexpr double kKineticFraction = 0.05;
  static constexpr double kApparentRadius = 0.01, kApparentVolume = 0.03, kRimRadius = 0.02, kDepth = 0.03;
  static constexpr int kStableChecks = 10;
  static constexpr const char* kText =
      "apparent radius within 1%, apparent volume 3%, fitted rim radius 2% and depth 3% of their values at the start "
      "of a window of 10 checks (end_time/100 apart), and the bed's kinetic energy (escaped particles excluded) < 5% "
      "of the impact energy";
  /// The window's start: apparent radius, apparent volume, rim radius, depth (0: none found).
  double start[4] = {-1.0, -1.0, -1.0, -1.0};
  double kinetic_fraction = 1.0;
  int stable = 0;
  bool stopped = false;
  /// Take one check (each measure 0 while there is none: no crater is no change).
  void check(double R_app, double V_app, double R_rim, double depth, double bed_kinetic_fraction);
};

/// How much a measure moved over the last window of the automatic end's checks (the last
/// check against the one kStableChecks before it): the crater's drift at the end.
struct CraterDrift {
  double window_s = 0.0;
  double rim_radius = 0.0, depth = 0.0, apparent_radius = 0.0, apparent_volume = 0.0;  ///< [m], [m^3]
  bool known = false;  ///< enough checks
};

class CraterHistory {
 public:
  /// A check every `interval` [s] from t = interval; `auto_end` applies the rule.
  void start(double interval, bool auto_end);
  bool due(double t) const { return t >= next_; }
  /// Record the check at time t (the crater's rim and depth are 0 where none was found).
  void record(double t, const CraterMetrics& c, const SurfaceProfile& profile, double kinetic_fraction,
              double escaped_kinetic_fraction);
  bool stopped() const { return rule_.stopped; }
  const AutoEndRule& rule() const { return rule_; }
  const std::vector<CraterSample>& samples() const { return samples_; }
  CraterDrift drift() const;
  /// crater_history.csv.
  CsvTable table() const;
  /// profile_history.csv: the surface profile z_s(r) at every check (t, r, z; NaN where a bin
  /// holds no grounded particle), the crater's shape as it forms.
  CsvTable profileTable() const;
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

 private:
  double interval_ = 0.0, next_ = 0.0;
  bool auto_end_ = false;
  AutoEndRule rule_;
  std::vector<CraterSample> samples_;
  std::vector<double> profile_r_;  ///< bin centres of the recorded profiles [m]
  std::vector<double> profile_z_;  ///< one profile per sample, profile_r_.size() values each [m]
};

}  // namespace crater
