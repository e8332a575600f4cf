#include "measure/seismic_probes.hpp"

#include <cmath>
#include <cstdio>

#include "measure/low_pass.hpp"
#include "measure/strike_state.hpp"

namespace crater {

void SeismicProbes::configure(const Scene& s, const GaussianKernel& kernel, double vp0) {
  kernel_ = kernel;
  // Probe cadence: by default fine enough to see the slowest wave (V_p at P_0) cross a lattice
  // spacing twice, so that the first motion and the peaks are resolved in a long run too (at
  // end_time / 2000 a 0.3 s run sampled every 150 us, longer than the first pulse at 5 cm; the
  // reference rz run reported first motions of either sign). probes.csv keeps the coarser
  // end_time / 2000 cadence. A given probe_interval is used for both.
  const double out_interval = s.run.end_time / 2000.0;
  interval_ = s.diagnostics.probe_interval > 0 ? s.diagnostics.probe_interval : std::min(out_interval, 0.5 * s.h / vp0);
  output_every_ = s.diagnostics.probe_interval > 0 ? 1 : std::max<long>(1, std::lround(out_interval / interval_));
  bandwidth_ = s.diagnostics.accelerometer_bandwidth;
  probes_.clear();
  for (double d : s.diagnostics.probe_depths)
    for (double r : s.diagnostics.probe_distances) probes_.push_back(Probe{d, r, {}, {}, 0});
}

void SeismicProbes::start() {
  for (auto& p : probes_) {
    p.az.clear();
    p.ar.clear();
    p.inside = 0;
  }
  t_samples_.clear();
  next_sample_ = 0.0;
}

void SeismicProbes::afterStep(double t, const Particles& P, const Rates& r) {
  if (t < next_sample_) return;
  next_sample_ += interval_;
  // Shepard-normalised kernel interpolation of the particles' accelerations at each probe:
  // a(x) = sum_j V_j a_j W_j / sum_j V_j W_j over target particles. Probes lie on the +x axis
  // (y = 0), so a mirror plane at y = 0 changes neither sum's ratio.
  t_samples_.push_back(t);
  const double rc2 = kernel_.radius() * kernel_.radius();
  for (auto& pr : probes_) {
    const Vec3 at(pr.distance, 0.0, -pr.depth);
    double sw = 0.0, sz = 0.0, sr = 0.0;
    for (size_t j = 0; j < P.size(); ++j) {
      if (!movingTarget(P, j)) continue;
      const double r2 = (P.x[j] - at).squaredNorm();
      if (r2 >= rc2) continue;
      const double w = kernel_.value(r2) * P.mass[j] / P.rho[j];
      sw += w;
      sz += w * r.dv[j].z();
      sr += w * r.dv[j].x();
    }
    if (sw > 0) pr.inside = 1;
    pr.az.push_back(sw > 0 ? sz / sw : 0.0);
    pr.ar.push_back(sw > 0 ? sr / sw : 0.0);
  }
}

std::vector<ProbeSummary> SeismicProbes::summary() const {
  std::vector<ProbeSummary> out;
  for (const auto& pr : probes_) {
    ProbeSummary s;
    s.depth = pr.depth;
    s.distance = pr.distance;
    s.inside = pr.inside != 0;
    size_t k = 0;
    for (size_t i = 0; i < pr.az.size(); ++i)
      if (std::abs(pr.az[i]) > std::abs(pr.az[k])) k = i;
    for (double v : pr.ar)
      if (std::abs(v) > std::abs(s.peak_ar)) s.peak_ar = v;
    if (!pr.az.empty()) {
      s.peak_az = pr.az[k];
      s.t_peak_az = t_samples_[k];
    }
    for (double v : lowPass(t_samples_, pr.az, bandwidth_))
      if (std::abs(v) > std::abs(s.peak_az_filtered)) s.peak_az_filtered = v;
    for (size_t i = 0; i < pr.az.size(); ++i)
      if (std::abs(pr.az[i]) > 0.1 * std::abs(pr.az[k]) && pr.az[k] != 0.0) {
        s.first_motion = pr.az[i] > 0 ? "up" : "down";
        s.t_first_motion = t_samples_[i];
        break;
      }
    out.push_back(s);
  }
  return out;
}

CsvTable SeismicProbes::table() const {
  CsvTable t;
  t.columns = {"t_s"};
  for (const auto& pr : probes_) {
    char name[48];
    std::snprintf(name, sizeof name, "az_d%.4g_r%.4g", pr.depth, pr.distance);
    t.columns.push_back(name);
    std::snprintf(name, sizeof name, "ar_d%.4g_r%.4g", pr.depth, pr.distance);
    t.columns.push_back(name);
  }
  for (size_t s = 0; s < t_samples_.size(); s += size_t(output_every_)) {
    std::vector<double> row{t_samples_[s]};
    for (const auto& pr : probes_) {
      row.push_back(pr.az[s]);
      row.push_back(pr.ar[s]);
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

void SeismicProbes::save(BinaryWriter& w) const {
  w.put(uint64_t(probes_.size()));
  for (const auto& p : probes_) {
    w.put(p.depth);
    w.put(p.distance);
    w.put(p.az);
    w.put(p.ar);
    w.put(p.inside);
  }
  w.put(t_samples_);
  w.put(next_sample_);
}

void SeismicProbes::load(BinaryReader& r) {
  uint64_t n = 0;
  r.get(n);
  if (n > 100000) throw std::runtime_error("checkpoint: corrupt probe count");
  probes_.resize(n);
  for (auto& p : probes_) {
    r.get(p.depth);
    r.get(p.distance);
    r.get(p.az);
    r.get(p.ar);
    r.get(p.inside);
  }
  r.get(t_samples_);
  r.get(next_sample_);
}

}  // namespace crater
