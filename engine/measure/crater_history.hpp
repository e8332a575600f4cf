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

/// The automatic end, in two steps. First the apparent crater has formed: its volume has grown
/// by no more than kApparentVolume of its value at the start of a window of kStableChecks checks
/// (a tenth of end_time; the slumping walls' infill after it does not count), with the bed's
/// kinetic energy (the escaped ejecta's left out) below kKineticFraction of the impact energy.
/// Then the run goes on for kSettleChecks more checks, while the rim settles (the landed ejecta
/// slump), and stops: the stop no longer waits for the crater to hold still. It never does: the
/// target's waves, undamped in the fixed container, keep 0.5-1% of the impact energy moving, and
/// the crater creeps under them (the reference rz scene's apparent radius +6% from 120 to 300 ms,
/// d_c -4.5%, the rim crest jumping to ridges). A rule that waited for all four measures to hold
/// stopped wherever the creep paused (96-288 ms for 8 jitter replicates of one scene); the volume
/// stops growing at 75-90 ms in each of them.
/// Tolerances are fractions of the crater, not of h, so that the stop does not move with the
/// resolution. crater.drift then reports the creep over the last window.
struct AutoEndRule {
  static constexpr double kKineticFraction = 0.05;
  static constexpr double kApparentVolume = 0.02;
  static constexpr int kStableChecks = 10, kSettleChecks = 10;
  static constexpr const char* kText =
      "the apparent crater formed (its volume grown by at most 2% of its value at the start of a window of 10 checks, "
      "end_time/100 apart, with the bed's kinetic energy (escaped particles excluded) < 5% of the impact energy), "
      "then 10 checks more while the rim settles";
  double start = -1.0;  ///< the apparent volume at the window's start (0: none found)
  double kinetic_fraction = 1.0;
  int stable = 0;    ///< checks within the tolerance of the window's start
  int settled = -1;  ///< checks since the crater formed; -1 before
  double formed_t = -1.0;  ///< the time it formed [s]; -1 before
  bool stopped = false;
  /// Take one check at time t (the apparent volume 0 while there is none: no crater is no change).
  void check(double t, double V_app, double bed_kinetic_fraction);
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
