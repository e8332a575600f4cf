#pragma once
/// @file gaussian_exp.hpp
/// @brief exp(x) on the Gaussian kernel's range, -25.3 <= x <= 0 (a cut-off up to the 5 h that
/// a scene may ask for), for one double or for Lanes, in arithmetic that vectorises. libm's exp
/// is a function call that cannot be vectorised (glibc declares its SIMD variants only under
/// -ffast-math); it was 14% of the pair loop's time.
///
/// Method (the textbook one): exp(x) = 2^-k exp(r) with k = round(-x / ln 2), so |r| <= ln2 / 2;
/// k by the round-to-nearest of adding 1.5 * 2^52; r = x + k ln2 in two parts (Cody and Waite:
/// k ln2_hi is exact for k < 2^11); exp(r) by its Taylor series to r^13 (truncation < 5e-18
/// relative); 2^-k built in the exponent bits. The scalar and the lane version are one template,
/// so the kernel's value (kernel.hpp) and the pair loop's agree bit for bit. The largest relative
/// error against the exact exp is below kGaussianExpMaxRelError (test_kernel measures it on 2e5
/// points; under one unit in the last place). It is not libm's exp bit for bit, so results differ
/// from a libm build at round-off (docs/performance.md, the pair loop).
#include "sph/lanes.hpp"

namespace crater {

constexpr double kGaussianExpMinArg = -25.3;
constexpr double kGaussianExpMaxRelError = 3e-16;

namespace detail {
template <class T> struct IntOf;
template <> struct IntOf<double> { using type = int64_t; };
template <> struct IntOf<Lanes> { using type = IntLanes; };
inline double clampExpArg(double x) { return x < kGaussianExpMinArg ? kGaussianExpMinArg : (x > 0.0 ? 0.0 : x); }
inline Lanes clampExpArg(Lanes x) { return minLanes(maxLanes(x, broadcast(kGaussianExpMinArg)), broadcast(0.0)); }
}  // namespace detail

/// exp(x) for kGaussianExpMinArg <= x <= 0 (clamped to that range); T is double or Lanes.
template <class T>
inline T gaussianExp(T x) {
  using I = typename detail::IntOf<T>::type;
  x = detail::clampExpArg(x);
  const T shifter = T() + 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const T big = x * -1.4426950408889634 + shifter;
  const T kd = big - shifter;                   // k = round(-x / ln 2), 0 .. 37
  const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
  const T r = (x + kd * ln2_hi) + kd * ln2_lo;
  T p = r * (1.0 / 6227020800.0) + 1.0 / 479001600.0;  // 1/13!, 1/12!
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  const I k = bitCast<I>(big) - bitCast<I>(shifter);  // the low bits of big hold k
  const I one = bitCast<I>(T() + 1.0);  // 1023 << 52
  return p * bitCast<T>(one - (k << 52));             // times 2^-k
}

}  // namespace crater
