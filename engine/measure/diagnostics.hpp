#pragma once
/// @file diagnostics.hpp
/// @brief What the reference study measured besides the crater (docs/model.md 6): seismic probes, the signed peak vertical acceleration map, pressure attenuation
/// when the shock reaches the container with the peak-pressure envelope beside it, and the
/// isobaric-core peak pressure. Each is its own recorder; this holds them and the struck state
/// they share, steps them after every time step and saves them with checkpoints.
#include <string>
#include <utility>
#include <vector>

#include "measure/core_pressure.hpp"
#include "measure/crater_profile.hpp"
#include "measure/peak_acceleration.hpp"
#include "measure/seismic_probes.hpp"
#include "measure/shock_attenuation.hpp"
#include "measure/strike_state.hpp"
#include "scene/scene.hpp"
#include "sph/rates.hpp"

namespace crater {

/// The diagnostics of a finished run.
struct DiagnosticsResult {
  double P0 = 1.0, cs0 = 1.0;  ///< P_0 = rho_0 g r_p [Pa] and c_s0 = V_p(P_0) [m/s]
  std::vector<ProbeSummary> probes;
  PeakAccelerationResult peak_acceleration;
  AttenuationResult attenuation;
  PeakPressureResult peak_pressure;
  CorePressureResult core;
};

class ImpactDiagnostics {
 public:
  /// Settings from the scene (also before loading a checkpoint).
  void configure(const Scene& s, const Material& target, const RateEvaluator& ev);
  /// Start at t = 0 with the struck state: records each particle's initial position and pressure.
  void start(const Particles& P, const RateEvaluator& ev);
  /// After a step to time t with the step's (corrector) rates.
  void afterStep(double t, const Particles& P, const Rates& r, const RateEvaluator& ev);
  /// Individual time steps: the particles listed in `finished` are at the end of one of their
  /// own steps at time t (with that step's corrector rates), between two synchronised times.
  /// Their peaks (acceleration, pressure change, core pressure) see them there, so a peak is
  /// sampled at each particle's own steps as with global steps, not only at the cycle's end.
  void afterParticleSteps(double t, const Particles& P, const Rates& r, const RateEvaluator& ev,
                          const std::vector<uint32_t>& finished);
  /// The summary (the fits need the crater's rim radius).
  DiagnosticsResult finish(const CraterMetrics& crater) const;
  /// probes.csv, peak_acceleration.csv and attenuation.csv.
  std::vector<std::pair<std::string, CsvTable>> tables() const;

  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

  const SeismicProbes& probes() const { return probes_; }
  bool shockArrived() const { return attenuation_.arrived(); }

 private:
  double h_ = 0.0, P0_ = 1.0, cs0_ = 1.0, fit_limit_ = 0.0;
  bool enabled_ = false;
  StrikeState strike_;
  SeismicProbes probes_;
  PeakAcceleration peak_acceleration_;
  ShockAttenuation attenuation_;
  CorePressure core_;
};

}  // namespace crater
