// Unit: the accelerometer's low-pass (measure/low_pass.hpp) on synthetic signals: a sine at the
// stated bandwidth comes out at 1/sqrt 2 of its amplitude, one a decade below passes, one a
// decade above is cut to about 1/100; unevenly spaced samples give the even samples' answer;
// a velocity fed through it gives the filtered acceleration.
#include <gtest/gtest.h>

#include <cmath>

#include "measure/low_pass.hpp"

using namespace crater;

namespace {
constexpr double kBandwidth = 1e4;  // Hz

/// Peak |output| over the last half of a sine of frequency f through the filter, sampled at
/// `per_period` samples per period (every other interval stretched by `uneven`).
double gain(double f, int per_period, double uneven = 1.0) {
  std::vector<double> t, x;
  const double dt = 1.0 / (f * per_period);
  double time = 0.0;
  for (int i = 0; time < 40.0 / f; ++i) {
    t.push_back(time);
    x.push_back(std::sin(2 * M_PI * f * time));
    time += (i % 2 ? uneven : 2.0 - uneven) * dt;
  }
  const std::vector<double> y = lowPass(t, x, kBandwidth);
  double peak = 0.0;
  for (size_t i = 0; i < y.size(); ++i)
    if (t[i] > 20.0 / f) peak = std::max(peak, std::abs(y[i]));
  return peak;
}
}  // namespace

TEST(LowPass, PassesBelowCutsAboveAndIsMinus3dBAtTheBandwidth) {
  const double at = gain(kBandwidth, 200), below = gain(0.1 * kBandwidth, 200), above = gain(10 * kBandwidth, 200);
  std::printf("gain at 0.1, 1, 10 x bandwidth: %.4f %.4f %.4f\n", below, at, above);
  EXPECT_NEAR(at, 1.0 / std::sqrt(2.0), 0.005);
  EXPECT_GT(below, 0.99);
  // Two poles: 1 / (1 + (f/f0)^2) with f0 = 1.554 x bandwidth: 0.0236 at ten times it.
  EXPECT_NEAR(above, 1.0 / (1.0 + std::pow(10.0 / 1.5538, 2)), 0.002);
}

TEST(LowPass, UnevenSamplesGiveTheEvenSamplesAnswer) {
  const double even = gain(kBandwidth, 200), uneven = gain(kBandwidth, 200, 0.4);
  EXPECT_NEAR(uneven, even, 0.002);
}

TEST(LowPass, AVelocityThroughItGivesTheFilteredAcceleration) {
  // v = sin(w t): a = w cos(w t), whose filtered amplitude is w times the gain at f.
  const double f = kBandwidth, w = 2 * M_PI * f, tau = lowPassTau(kBandwidth);
  LowPass2 filter;
  double peak = 0.0;
  for (int i = 0; i <= 8000; ++i) {
    const double t = i / (200.0 * f);
    filter.sample(t, std::sin(w * t), tau);
    if (t > 20.0 / f) peak = std::max(peak, std::abs(filter.outputRate(tau)));
  }
  EXPECT_NEAR(peak / w, 1.0 / std::sqrt(2.0), 0.005);
}
