#pragma once
/// @file peak_acceleration.hpp
/// @brief The map of each target particle's signed peak vertical acceleration (upward near the
/// surface, downward deeper), and its peak magnitude 0.5 cm deep against distance / R_rim with
/// a power-law fit (docs/model.md 6).
#include <array>
#include <vector>

#include "measure/crater_profile.hpp"
#include "measure/strike_state.hpp"
#include "power_law_fit.hpp"
#include "util/csv_table.hpp"

namespace crater {

struct PeakAccelerationResult {
  double depth = 0.0;  ///< the lattice layer nearest 0.5 cm depth [m]
  /// Per h-wide distance bin: distance [m], distance / R_rim, peak |a_z| [m/s^2].
  std::vector<std::array<double, 3>> curve;
  bool fitted = false;
  analysis::PowerLawFit fit;  ///< peak |a_z| = C (distance / R_rim)^k, from the rim to 2h inside the wall
};

class PeakAcceleration {
 public:
  void start(size_t n) { peak_az_.assign(n, 0.0); }
  /// `only` (when given) lists the particles to look at.
  void afterStep(const Particles& P, const Rates& r, const std::vector<uint32_t>* only = nullptr);
  /// `h`: lattice spacing; `fit_limit`: the largest distance in the fit [m].
  PeakAccelerationResult finish(const CraterMetrics& crater, const StrikeState& strike, double h,
                                double fit_limit) const;
  /// peak_acceleration.csv: start position and signed peak a_z of every particle that moved.
  CsvTable table(const StrikeState& strike) const;
  void save(BinaryWriter& w) const { w.put(peak_az_); }
  void load(BinaryReader& r) { r.get(peak_az_); }

 private:
  std::vector<double> peak_az_;  ///< signed vertical acceleration of largest magnitude
};

}  // namespace crater
