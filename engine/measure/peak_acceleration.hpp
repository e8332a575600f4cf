#pragma once
/// @file peak_acceleration.hpp
/// @brief The map of each target particle's signed peak vertical acceleration (upward near the
/// surface, downward deeper), and its peak magnitude 0.5 cm deep against distance / R_rim with
/// a power-law fit (docs/model.md 6); beside it the same peak as an accelerometer of a finite
/// bandwidth records it (low_pass.hpp), fitted against distance / R_rim and against distance.
#include <array>
#include <vector>

#include "measure/crater_profile.hpp"
#include "measure/low_pass.hpp"
#include "measure/strike_state.hpp"
#include "power_law_fit.hpp"
#include "util/csv_table.hpp"

namespace crater {

struct PeakAccelerationResult {
  double depth = 0.0;  ///< the lattice layer nearest 0.5 cm depth [m]
  /// Per h-wide distance bin: distance [m], distance / R_rim, peak |a_z| [m/s^2], and the
  /// filtered peak [m/s^2].
  std::vector<std::array<double, 4>> curve;
  bool fitted = false;
  analysis::PowerLawFit fit;  ///< peak |a_z| = C (distance / R_rim)^k, from the rim to 2h inside the wall
  /// The accelerometer's view: the -3 dB bandwidth [Hz] and the fits of the filtered peak.
  double bandwidth = 0.0;
  bool filtered_fitted = false;
  analysis::PowerLawFit filtered_fit;  ///< filtered peak = C (distance / R_rim)^k, the same range
  /// Against distance in cm, from 1.25 apparent radii (about the rim, without its jumps) to 2h
  /// inside the wall: peak = C (distance / 1 cm)^k, raw and filtered.
  double fit_cm_from = 0.0;  ///< [m]
  bool fitted_cm = false;
  analysis::PowerLawFit fit_cm, filtered_fit_cm;
  /// The filtered peak at the rim, from its fit (the raw one: fit.coefficient()).
  double filtered_at_rim = 0.0;
};

class PeakAcceleration {
 public:
  /// `h`: lattice spacing; `bandwidth`: the accelerometer's -3 dB bandwidth [Hz].
  void configure(double h, double bandwidth);
  /// At the strike: the filter follows the particles of the 0.5 cm layer.
  void start(const StrikeState& strike);
  /// At time t; `only` (when given) lists the particles to look at.
  void afterStep(double t, const Particles& P, const Rates& r, const std::vector<uint32_t>* only = nullptr);
  /// `fit_limit`: the largest distance in the fit [m].
  PeakAccelerationResult finish(const CraterMetrics& crater, const StrikeState& strike, double fit_limit) const;
  /// peak_acceleration.csv: start position and signed peak a_z of every particle that moved.
  CsvTable table(const StrikeState& strike) const;
  void save(BinaryWriter& w) const { w.put(peak_az_); w.put(layer_); w.put(layer_slot_); w.put(filter_); w.put(peak_filtered_); }
  void load(BinaryReader& r) { r.get(peak_az_); r.get(layer_); r.get(layer_slot_); r.get(filter_); r.get(peak_filtered_); }

 private:
  double h_ = 0.0, bandwidth_ = 1e4, depth_ = 0.0;
  std::vector<double> peak_az_;  ///< signed vertical acceleration of largest magnitude
  std::vector<uint32_t> layer_;  ///< the particles of the 0.5 cm layer
  std::vector<int32_t> layer_slot_;  ///< per particle: its place in layer_, -1 outside it
  std::vector<LowPass2> filter_;  ///< per layer particle: its vertical velocity through the filter
  std::vector<double> peak_filtered_;  ///< per layer particle: the filtered |a_z|'s peak
};

}  // namespace crater
