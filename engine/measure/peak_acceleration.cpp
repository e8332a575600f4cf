#include "measure/peak_acceleration.hpp"

#include <cmath>

namespace crater {

void PeakAcceleration::afterStep(const Particles& P, const Rates& r, const std::vector<uint32_t>* only) {
  const size_t n = std::min(P.size(), peak_az_.size());
  const size_t count = only ? only->size() : n;
  // Per-particle maxima: independent, so the same in any thread order.
#pragma omp parallel for schedule(static)
  for (size_t q = 0; q < count; ++q) {
    const size_t i = only ? (*only)[q] : q;
    if (i >= n || !movingTarget(P, i)) continue;
    const double az = r.dv[i].z();
    if (std::abs(az) > std::abs(peak_az_[i])) peak_az_[i] = az;
  }
}

PeakAccelerationResult PeakAcceleration::finish(const CraterMetrics& crater, const StrikeState& strike, double h,
                                                double fit_limit) const {
  PeakAccelerationResult out;
  const auto& x0 = strike.x0;
  // The lattice layer nearest 0.5 cm depth: layer k starts at depth (k + 1/2) h; particles keep
  // their start positions to well within h/4 through the settling.
  out.depth = (std::max(0.0, double(std::lround(0.005 / h - 0.5))) + 0.5) * h;
  std::vector<double> bin_peak;
  for (size_t i = 0; i < x0.size() && i < peak_az_.size(); ++i) {
    if (std::abs(-x0[i].z() - out.depth) > 0.25 * h || peak_az_[i] == 0.0) continue;
    const size_t b = size_t(std::hypot(x0[i].x(), x0[i].y()) / h);
    if (b >= bin_peak.size()) bin_peak.resize(b + 1, 0.0);
    bin_peak[b] = std::max(bin_peak[b], std::abs(peak_az_[i]));
  }
  std::vector<double> xs, ys;
  for (size_t b = 0; b < bin_peak.size(); ++b) {
    const double dist = (double(b) + 0.5) * h;
    if (bin_peak[b] <= 0.0) continue;
    const double q = crater.rim_radius > 0 ? dist / crater.rim_radius : 0.0;
    out.curve.push_back({dist, q, bin_peak[b]});
    if (crater.found && dist >= crater.rim_radius && dist <= fit_limit) {
      xs.push_back(q);
      ys.push_back(bin_peak[b]);
    }
  }
  if (xs.size() >= 3) {
    out.fitted = true;
    out.fit = analysis::fitPowerLaw(xs, ys);
  }
  return out;
}

CsvTable PeakAcceleration::table(const StrikeState& strike) const {
  CsvTable t;
  t.columns = {"x0_m", "y0_m", "z0_m", "peak_az_m_s2"};
  for (size_t i = 0; i < strike.x0.size() && i < peak_az_.size(); ++i)
    if (peak_az_[i] != 0.0) t.rows.push_back({strike.x0[i].x(), strike.x0[i].y(), strike.x0[i].z(), peak_az_[i]});
  return t;
}

}  // namespace crater
