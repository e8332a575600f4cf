#pragma once
/// @file diagnostics.hpp
/// @brief What the reference study measured besides the crater (MODEL.md section 6): seismic
/// probes, the signed peak vertical acceleration map, pressure attenuation when the shock
/// reaches the container (and, beside it, the peak-pressure envelope), and the isobaric-core
/// peak pressure. Updated after every step, per particle (deterministic), saved with checkpoints.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "util/binary_io.hpp"
#include "measure/crater_profile.hpp"
#include "sph/rates.hpp"
#include "scene/scene.hpp"

namespace crater {

class ImpactDiagnostics {
 public:
  ImpactDiagnostics() = default;
  /// Settings from the scene (also before loading a checkpoint).
  void configure(const Scene& s, const Material& target, const RateEvaluator& ev);
  /// Start at t = 0 with the struck state: records each particle's initial position and pressure.
  void start(const Particles& P, const RateEvaluator& ev);
  /// After a step to time t with the step's (corrector) rates.
  void afterStep(double t, const Particles& P, const Rates& r, const RateEvaluator& ev);
  /// Summary for result.json (fits need the crater's rim radius); writes probes.csv,
  /// peak_acceleration.csv and attenuation.csv into `dir` when it is not empty.
  nlohmann::json finish(const CraterMetrics& crater, const std::string& dir) const;

  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

  struct Probe {
    double depth = 0.0, distance = 0.0;
    std::vector<double> az, ar;  ///< histories at the sample times
    uint8_t inside = 0;          ///< 1 once any target particle was within the kernel's reach
  };
  const std::vector<Probe>& probes() const { return probes_; }
  const std::vector<double>& sampleTimes() const { return t_samples_; }
  bool shockArrived() const { return arrived_; }

 private:
  // settings
  double h_ = 0.0, rc_ = 0.0, r_p_ = 0.005, P0_ = 1.0, cs0_ = 1.0, interval_ = 1e-5, wall_reach_ = 0.0;
  long output_every_ = 1;  ///< probes.csv keeps every this many samples
  TargetSpec target_;
  GaussianKernel kernel_{1.0, 2.0, 3};
  bool enabled_ = false;
  // state
  std::vector<Probe> probes_;
  std::vector<double> t_samples_;
  double next_sample_ = 0.0;
  std::vector<Vec3> x0_;          ///< initial positions (per particle id order at start)
  std::vector<double> p0_;        ///< initial pressures
  std::vector<double> peak_az_;   ///< signed vertical acceleration of largest magnitude
  double core_peak_ = 0.0, core_peak_t_ = 0.0;
  uint8_t core_seen_ = 0;         ///< a target particle came within r_p of the impact point
  bool arrived_ = false;
  double t_arrival_ = 0.0;
  std::vector<double> att_l_, att_p_;  ///< snapshot at arrival: l / r_p, P / P_0
  std::vector<double> peak_dp_;   ///< largest pressure rise above the particle's initial pressure
  void sampleProbes(double t, const Particles& P, const Rates& r);
};

}  // namespace crater
