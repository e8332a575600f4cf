#pragma once
/// @file energy_log.hpp
/// @brief The energy budget recorded over a run (energy.csv): its records at a fixed cadence,
/// the largest error of the total, and the deficit that tells an instability from physics.
#include <vector>

#include "measure/energy.hpp"
#include "util/binary_io.hpp"
#include "util/csv_table.hpp"

namespace crater {

class EnergyLog {
 public:
  /// Start a run's log: `interval` between records [s], the wall's internal energy at the
  /// strike, the elastic energy the moving particles then store and the impact energy [J].
  void start(double interval, double wall_internal0, double stored0, double impact);
  /// Record the budget at time t; `keep_cadence`: a record off the cadence (a segment's end)
  /// that does not shift the next regular one.
  void record(const Particles& P, double g, double t, bool keep_cadence = false);
  /// A record is due at time t.
  bool due(double t) const { return t >= next_; }
  const std::vector<EnergyBudget>& records() const { return records_; }
  double impactEnergy() const { return impact_; }
  double storedEnergy() const { return stored0_; }
  /// Max |E(t) - E(0)| / impact kinetic energy over the records.
  double error() const;
  /// How far motion drew on energy the run never had: the largest, over the records, of
  /// -(U + W) - E_stored (internal energy of the moving particles plus the wall's take, below
  /// minus the elastic energy stored at the strike), over the impact energy; 0 when it never
  /// went below. The kinetic energy can then exceed the impact energy plus what gravity
  /// released: a numerical instability, not physics (docs/validation.md, oblique impact).
  double deficit() const;
  /// energy.csv.
  CsvTable table() const;
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

 private:
  double interval_ = 0.0, next_ = 0.0, wall0_ = 0.0, stored0_ = 0.0, impact_ = 0.0;
  std::vector<EnergyBudget> records_;
};

}  // namespace crater
