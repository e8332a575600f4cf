#pragma once
/// @file seismic_probes.hpp
/// @brief The seismic probes of docs/model.md 6: vertical and radial
/// acceleration histories at points below the surface (every depth x every distance, on the +x
/// axis), their peaks and first motion.
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "sph/kernel.hpp"
#include "sph/particles.hpp"
#include "util/binary_io.hpp"
#include "util/csv_table.hpp"

namespace crater {

struct ProbeSummary {
  double depth = 0.0, distance = 0.0;  ///< [m]
  bool inside = false;                  ///< a target particle was ever within the kernel's reach
  double peak_az = 0.0, t_peak_az = 0.0, peak_ar = 0.0;  ///< signed peaks [m/s^2], time [s]
  /// The signed peak a_z as an accelerometer of the scene's bandwidth records it (low_pass.hpp).
  double peak_az_filtered = 0.0;
  std::string first_motion = "none";   ///< up | down | none: the first sample above 10% of the peak
  double t_first_motion = 0.0;
};

class SeismicProbes {
 public:
  /// Probe positions and cadence from the scene; `vp0` is V_p at the reference pressure P_0.
  void configure(const Scene& s, const GaussianKernel& kernel, double vp0);
  void start();
  /// Sample the accelerations when a sample is due.
  void afterStep(double t, const Particles& P, const Rates& r);
  std::vector<ProbeSummary> summary() const;
  /// probes.csv: t and, per probe, a_z and a_r (every output_every-th sample).
  CsvTable table() const;
  void save(BinaryWriter& w) const;
  void load(BinaryReader& r);

  struct Probe {
    double depth = 0.0, distance = 0.0;
    std::vector<double> az, ar;  ///< histories at the sample times
    uint8_t inside = 0;          ///< 1 once any target particle was within the kernel's reach
  };
  const std::vector<Probe>& probes() const { return probes_; }
  const std::vector<double>& sampleTimes() const { return t_samples_; }

 private:
  GaussianKernel kernel_{1.0, 2.0, 3};
  double interval_ = 1e-5;
  double bandwidth_ = 1e4;  ///< the accelerometer's -3 dB bandwidth [Hz]
  long output_every_ = 1;  ///< probes.csv keeps every this many samples
  std::vector<Probe> probes_;
  std::vector<double> t_samples_;
  double next_sample_ = 0.0;
};

}  // namespace crater
