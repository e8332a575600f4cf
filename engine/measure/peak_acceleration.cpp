#include "measure/peak_acceleration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace crater {

void PeakAcceleration::configure(double h, double bandwidth) {
  h_ = h;
  bandwidth_ = bandwidth;
  // The lattice layer nearest 0.5 cm depth: layer k starts at depth (k + 1/2) h.
  depth_ = (std::max(0.0, double(std::lround(0.005 / h - 0.5))) + 0.5) * h;
}

void PeakAcceleration::start(const StrikeState& strike) {
  peak_az_.assign(strike.x0.size(), 0.0);
  layer_.clear();
  layer_slot_.assign(strike.x0.size(), -1);
  // Particles keep their start positions to well within h/4 through the settling (and a
  // jittered lattice moves them by at most h/4): within h/2 of the layer is that layer alone.
  for (size_t i = 0; i < strike.x0.size(); ++i)
    if (std::abs(-strike.x0[i].z() - depth_) < 0.5 * h_) {
      layer_slot_[i] = int32_t(layer_.size());
      layer_.push_back(uint32_t(i));
    }
  filter_.assign(layer_.size(), LowPass2{});
  peak_filtered_.assign(layer_.size(), 0.0);
}

void PeakAcceleration::afterStep(double t, const Particles& P, const Rates& r, const std::vector<uint32_t>* only) {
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
  // The accelerometer's view of the layer: each particle's vertical velocity at the end of each
  // of its steps through the filter (a particle outside `only` is between its steps: its sample
  // is taken when its step ends). A sample at the time of its last one is skipped by the filter.
  // Serial: a few hundred (rz) to a few thousand (3d) particles.
  const double tau = lowPassTau(bandwidth_);
  auto sample = [&](size_t q) {
    const uint32_t i = layer_[q];
    if (i >= P.size() || !movingTarget(P, i)) return;
    filter_[q].sample(t, P.v[i].z(), tau);
    peak_filtered_[q] = std::max(peak_filtered_[q], std::abs(filter_[q].outputRate(tau)));
  };
  if (!only) {
    for (size_t q = 0; q < layer_.size(); ++q) sample(q);
    return;
  }
  for (uint32_t i : *only)
    if (i < layer_slot_.size() && layer_slot_[i] >= 0) sample(size_t(layer_slot_[i]));
}

PeakAccelerationResult PeakAcceleration::finish(const CraterMetrics& crater, const StrikeState& strike,
                                                double fit_limit) const {
  PeakAccelerationResult out;
  const auto& x0 = strike.x0;
  const double h = h_;
  out.depth = depth_;
  out.bandwidth = bandwidth_;
  std::vector<double> bin_peak, bin_filtered;
  for (size_t q = 0; q < layer_.size(); ++q) {
    const uint32_t i = layer_[q];
    if (i >= x0.size() || i >= peak_az_.size() || peak_az_[i] == 0.0) continue;
    const size_t b = size_t(std::hypot(x0[i].x(), x0[i].y()) / h);
    if (b >= bin_peak.size()) {
      bin_peak.resize(b + 1, 0.0);
      bin_filtered.resize(b + 1, 0.0);
    }
    bin_peak[b] = std::max(bin_peak[b], std::abs(peak_az_[i]));
    bin_filtered[b] = std::max(bin_filtered[b], peak_filtered_[q]);
  }
  out.fit_cm_from = crater.apparent_found ? 1.25 * crater.apparent_radius : crater.rim_radius;
  std::vector<double> xs, ys, fs, xc, yc, fc;
  for (size_t b = 0; b < bin_peak.size(); ++b) {
    const double dist = (double(b) + 0.5) * h;
    if (bin_peak[b] <= 0.0) continue;
    const double q = crater.rim_radius > 0 ? dist / crater.rim_radius : 0.0;
    out.curve.push_back({dist, q, bin_peak[b], bin_filtered[b]});
    if (dist > fit_limit) continue;
    if (crater.found && dist >= crater.rim_radius && bin_filtered[b] > 0.0) {
      xs.push_back(q);
      ys.push_back(bin_peak[b]);
      fs.push_back(bin_filtered[b]);
    }
    if (out.fit_cm_from > 0.0 && dist >= out.fit_cm_from && bin_filtered[b] > 0.0) {
      xc.push_back(100.0 * dist);
      yc.push_back(bin_peak[b]);
      fc.push_back(bin_filtered[b]);
    }
  }
  if (xs.size() >= 3) {
    out.fitted = out.filtered_fitted = true;
    out.fit = analysis::fitPowerLaw(xs, ys);
    out.filtered_fit = analysis::fitPowerLaw(xs, fs);
    out.filtered_at_rim = out.filtered_fit.coefficient();
  }
  if (xc.size() >= 3) {
    out.fitted_cm = true;
    out.fit_cm = analysis::fitPowerLaw(xc, yc);
    out.filtered_fit_cm = analysis::fitPowerLaw(xc, fc);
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
