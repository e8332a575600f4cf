#pragma once
/// @file lanes.hpp
/// @brief Four doubles processed as one (GCC/Clang vector extensions: an AVX2 register on the
/// x86-64-v3 target of CMakeLists.txt, two SSE registers or scalar code elsewhere), for the
/// pair loop's neighbours. Written out instead of left to the auto-vectoriser, which kept the
/// loop scalar (measured: 5.4 against 4.2 us per particle with `#pragma omp simd`).
#include <cstdint>
#include <cstring>

namespace crater {

constexpr int kLanes = 4;
typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double))));
typedef int64_t IntLanes __attribute__((vector_size(kLanes * sizeof(int64_t))));

/// The bits of one type as another of the same size.
template <class To, class From>
inline To bitCast(const From& f) {
  static_assert(sizeof(To) == sizeof(From), "bitCast between types of one size");
  To t;
  std::memcpy(&t, &f, sizeof t);
  return t;
}

inline Lanes broadcast(double x) { return Lanes{x, x, x, x}; }
/// kLanes doubles from p (no alignment needed).
inline Lanes loadLanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline Lanes maxLanes(Lanes a, Lanes b) { return a < b ? b : a; }  // as std::max, lane by lane
inline Lanes minLanes(Lanes a, Lanes b) { return b < a ? b : a; }  // as std::min, lane by lane
inline Lanes absLanes(Lanes a) { return a < 0.0 ? -a : a; }
/// The lanes added in a fixed order, (l0 + l1) + (l2 + l3).
inline double sumLanes(Lanes v) { return (v[0] + v[1]) + (v[2] + v[3]); }
inline double maxOfLanes(Lanes v) {
  const double a = v[0] < v[1] ? v[1] : v[0], b = v[2] < v[3] ? v[3] : v[2];
  return a < b ? b : a;
}

}  // namespace crater
