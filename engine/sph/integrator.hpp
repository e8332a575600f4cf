#pragma once
/// @file integrator.hpp
/// @brief Second-order predictor-corrector (midpoint) time stepping with the yield return
/// applied to every predicted stress (docs/model.md sections 1 and 2).
#include "sph/rates.hpp"

namespace crater {

class Integrator {
 public:
  /// Advance P by one step, no longer than dt_max; returns the step taken.
  double step(Particles& P, RateEvaluator& ev, double dt_max);
  /// The rates of the corrector stage of the last step (for diagnostics).
  const Rates& lastRates() const { return r1_; }

  /// Radial return of the deviatoric stress of every particle, at its current density.
  static void applyYield(Particles& P, const std::vector<Material>& mats);
  /// Keep particles on the physical side of mirror planes and inside periodic intervals.
  static void applyBoundaries(Particles& P, const SolverConfig& cfg);
  /// The same for particle i alone.
  static void applyBoundaries(Particles& P, size_t i, const SolverConfig& cfg);

 private:
  Particles half_;
  Rates r0_, r1_;
  static void advance(const Particles& from, const Particles& vel_src, const Rates& r, double dt, Particles& to);
};

}  // namespace crater
