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
};

/// The automatic end: the run stops once R_rim and d_c have each stayed within h/2 of their
/// values at the start of a window of kStableChecks checks (a tenth of end_time) and the
/// kinetic energy is below kKineticFraction of the impact energy. (Elastic ringing in the
/// container keeps a few percent of the impact energy moving long after the crater is done:
/// measured 2.5% at 0.3 s in the 6 cm quick target, so a stricter energy test never ends.)
struct AutoEndRule {
  static constexpr double kKineticFraction = 0.05;
  static constexpr int kStableChecks = 10;
  static constexpr const char* kText =
      "R_rim and d_c within h/2 of their values at the start of a window of 10 checks (end_time/100 apart), and "
      "target kinetic energy < 5% of the impact energy";
  double last_R = -1.0, last_d = -1.0, kinetic_fraction = 1.0;  ///< last_*: window start
  int stable = 0;
  bool stopped = false;
  /// Take one check; `tolerance` is h/2.
  void check(double R, double d, double kinetic_fraction, double tolerance);
};

class CraterHistory {
 public:
  /// A check every `interval` [s] from t = interval; `auto_end` applies the rule.
  void start(double interval, bool auto_end);
  bool due(double t) const { return t >= next_; }
  /// Record the check at time t (the crater's rim and depth are 0 where none was found).
  void record(double t, const CraterMetrics& c, double kinetic_fraction, double escaped_kinetic_fraction, double h);
  bool stopped() const { return rule_.stopped; }
  const AutoEndRule& rule() const { return rule_; }
  const std::vector<CraterSample>& samples() const { return samples_; }
  /// crater_history.csv.
  CsvTable table() const;
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

 private:
  double interval_ = 0.0, next_ = 0.0;
  bool auto_end_ = false;
  AutoEndRule rule_;
  std::vector<CraterSample> samples_;
};

}  // namespace crater
