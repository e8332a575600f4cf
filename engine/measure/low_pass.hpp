#pragma once
/// @file low_pass.hpp
/// @brief The accelerometer's finite bandwidth: a two-pole low-pass (two identical first-order
/// sections in cascade) applied to a sampled signal, exact for a signal linear between its
/// samples, so that unevenly spaced samples (each particle's own time steps) are filtered as
/// well as even ones. The -3 dB frequency is the stated bandwidth.
#include <cmath>
#include <vector>

namespace crater {

/// Time constant of each section for a -3 dB point of the cascade at `bandwidth` [Hz]: each
/// section passes 1 / sqrt(1 + (f/f0)^2), the pair 1 / (1 + (f/f0)^2), which is 1/sqrt 2 at
/// f = f0 sqrt(sqrt 2 - 1).
inline double lowPassTau(double bandwidth) {
  const double f0 = bandwidth / std::sqrt(std::sqrt(2.0) - 1.0);
  return 1.0 / (2.0 * M_PI * f0);
}

/// One first-order section y' = (x - y) / tau over a step dt whose input goes linearly from x0
/// to x1: y(dt) = x1 + (y0 - x0) e^(-dt/tau) - s tau (1 - e^(-dt/tau)), s = (x1 - x0) / dt.
inline double lowPassSection(double y0, double x0, double x1, double dt, double tau) {
  const double e = std::exp(-dt / tau);
  return x1 + (y0 - x0) * e - (x1 - x0) * (tau / dt) * (1.0 - e);
}

/// The two-pole state of one signal. Started at rest at its first sample.
struct LowPass2 {
  double x = 0.0, y1 = 0.0, y2 = 0.0, t = 0.0;
  bool started = false;
  /// Take the sample x1 at time t1 (a sample at or before the last one is ignored).
  void sample(double t1, double x1, double tau) {
    if (!started) {
      *this = {x1, x1, x1, t1, true};
      return;
    }
    const double dt = t1 - t;
    if (!(dt > 0.0)) return;
    const double y1n = lowPassSection(y1, x, x1, dt, tau);
    y2 = lowPassSection(y2, y1, y1n, dt, tau);
    y1 = y1n;
    x = x1;
    t = t1;
  }
  /// The time derivative of the output: fed a velocity, this is the acceleration an
  /// accelerometer of this bandwidth records (the filter and the derivative commute).
  double outputRate(double tau) const { return (y1 - y2) / tau; }
};

/// A sampled signal (times t, values x) through the two-pole low-pass of `bandwidth` [Hz].
inline std::vector<double> lowPass(const std::vector<double>& t, const std::vector<double>& x, double bandwidth) {
  std::vector<double> out(x.size());
  const double tau = lowPassTau(bandwidth);
  LowPass2 f;
  for (size_t i = 0; i < x.size() && i < t.size(); ++i) {
    f.sample(t[i], x[i], tau);
    out[i] = f.y2;
  }
  return out;
}

}  // namespace crater
