#pragma once
/// @file parallel_for.hpp
/// @brief Loops over a few entries run on the calling thread: an OpenMP parallel region costs a
/// team start (about a microsecond, with an allocation) however short the loop, and individual
/// time steps run many stages of a dozen particles (block_integrator.hpp).
#include <cstddef>

namespace crater {

/// Below this many entries a loop runs on the calling thread.
constexpr size_t kSerialBelow = 256;

/// f(q) for q in [0, n), shared by the threads when n is large. Each f(q) must touch only its
/// own entries (a gather), so the result is the same either way.
template <class F>
void parallelFor(size_t n, F&& f) {
  if (n < kSerialBelow) {
    for (size_t q = 0; q < n; ++q) f(q);
    return;
  }
#pragma omp parallel for schedule(static)
  for (size_t q = 0; q < n; ++q) f(q);
}

/// Whether f(q) is true for some q in [0, n) (every f(q) is called: it may have effects).
template <class F>
bool parallelAny(size_t n, F&& f) {
  bool any = false;
  if (n < kSerialBelow) {
    for (size_t q = 0; q < n; ++q) any = f(q) || any;
    return any;
  }
#pragma omp parallel for schedule(static) reduction(|| : any)
  for (size_t q = 0; q < n; ++q) any = f(q) || any;
  return any;
}

}  // namespace crater
