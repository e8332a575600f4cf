#pragma once
/// @file core_pressure.hpp
/// @brief The isobaric core: the peak pressure within l <= r_p of the impact point (docs/model.md
/// 6), fitted across a velocity series by the report.
#include <cstdint>
#include <vector>

#include "measure/strike_state.hpp"
#include "materials/material.hpp"

namespace crater {

struct CorePressureResult {
  /// At h > r_p / 0.8 or so no particle comes within r_p of the impact point: the core is not
  /// resolved, and no number is better than a zero.
  bool resolved = false;
  double peak = 0.0, t_peak = 0.0;  ///< [Pa], [s]
};

class CorePressure {
 public:
  explicit CorePressure(double r_p = 0.005) : r_p_(r_p) {}
  void start() { *this = CorePressure(r_p_); }
  /// Particles' states at time t; `only` (when given) lists the particles to look at.
  void afterStep(double t, const Particles& P, const std::vector<Material>& mats,
                 const std::vector<uint32_t>* only = nullptr) {
    const size_t count = only ? only->size() : P.size();
    for (size_t q = 0; q < count; ++q) {
      const size_t i = only ? (*only)[q] : q;
      if (!movingTarget(P, i) || P.x[i].squaredNorm() > r_p_ * r_p_) continue;
      seen_ = 1;
      const double p = mats[P.material[i]].pressure(P.rho[i]);
      if (p > peak_) {
        peak_ = p;
        t_peak_ = t;
      }
    }
  }
  CorePressureResult result() const { return {seen_ != 0, peak_, t_peak_}; }
  void save(BinaryWriter& w) const { w.put(peak_); w.put(t_peak_); w.put(seen_); }
  void load(BinaryReader& r) { r.get(peak_); r.get(t_peak_); r.get(seen_); }

 private:
  double r_p_;
  double peak_ = 0.0, t_peak_ = 0.0;
  uint8_t seen_ = 0;  ///< a target particle came within r_p of the impact point
};

}  // namespace crater
