#pragma once
/// @file shock_attenuation.hpp
/// @brief Pressure attenuation (docs/model.md 6): the particle pressures
/// against l / r_p at the moment the shock reaches the container, fitted to
/// P/P_0 = 10^B (l/r_p)^(-alpha); beside it, the peak-pressure envelope (each particle's
/// largest pressure rise), which depends on no threshold or snapshot time.
#include <array>
#include <vector>

#include "measure/strike_state.hpp"
#include "scene/scene.hpp"
#include "util/csv_table.hpp"

namespace crater {

/// A fit P/P_0 = 10^B (l/r_p)^(-alpha) with standard errors, over `points` points.
struct AttenuationFit {
  bool fitted = false;
  double alpha = 0.0, se_alpha = 0.0, B = 0.0, se_B = 0.0;
  int points = 0;
};

struct AttenuationResult {
  bool arrived = false;
  double t_arrival = 0.0;        ///< [s]
  size_t particles = 0;          ///< in the snapshot
  AttenuationFit fit;            ///< over the snapshot's particles beyond l = r_p
};

struct PeakPressureResult {
  std::vector<std::array<double, 2>> curve;  ///< l / r_p, peak dP / P_0 per h-wide distance bin
  std::array<double, 2> fit_range{0.0, 0.0}; ///< l / r_p
  AttenuationFit fit;
};

class ShockAttenuation {
 public:
  /// `P0`: the reference pressure rho_0 g r_p; `wall`: the wall thickness.
  void configure(const Scene& s, double P0, double wall);
  void start(size_t n);
  void afterStep(double t, const Particles& P, const std::vector<Material>& mats, const StrikeState& strike);
  /// Only each listed particle's peak pressure change (individual steps: the particles at the
  /// end of one of their own steps, between synchronised times).
  void updatePeaks(const Particles& P, const std::vector<Material>& mats, const StrikeState& strike,
                   const std::vector<uint32_t>* only = nullptr);
  AttenuationResult attenuation() const;
  /// `fit_limit`: the largest distance in the envelope's fit [m].
  PeakPressureResult peakPressure(const StrikeState& strike, double fit_limit) const;
  /// attenuation.csv: the snapshot at arrival, l / r_p and P / P_0 per particle.
  CsvTable table() const;
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);
  bool arrived() const { return arrived_; }

 private:
  TargetSpec target_;
  double h_ = 0.0, r_p_ = 0.005, P0_ = 1.0, wall_ = 0.0;
  bool arrived_ = false;
  double t_arrival_ = 0.0;
  std::vector<double> att_l_, att_p_;  ///< snapshot at arrival: l / r_p, P / P_0
  std::vector<double> peak_dp_;        ///< largest pressure rise above the particle's initial pressure
};

}  // namespace crater
