#include "measure/crater_history.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crater {

void AutoEndRule::check(double t, double V_app, double kinetic) {
  kinetic_fraction = kinetic;
  if (settled >= 0) {
    if (++settled >= kSettleChecks) stopped = true;
    return;
  }
  // Against the value at the start of the current window, so that slow growth accumulates. Only
  // growth counts: once formed, the crater fills in as its walls slump (a glass bed at porosity
  // 0.3 loses 4-5% of its volume a window from 70 ms on, and a two-sided test never held). A
  // volume absent at both ends (no crater: an unstruck target) is no change either.
  const bool none = V_app == 0.0 && start == 0.0;
  if (none || (start > 0.0 && V_app > 0.0 && V_app - start <= kApparentVolume * start)) {
    ++stable;
  } else {
    stable = 0;
    start = V_app;
  }
  if (kinetic_fraction < kKineticFraction && stable >= kStableChecks) {
    formed_t = t;
    settled = 0;
  }
}

CraterDrift CraterHistory::drift() const {
  CraterDrift d;
  const size_t n = samples_.size(), k = size_t(AutoEndRule::kStableChecks);
  if (n <= k) return d;
  const CraterSample &a = samples_[n - 1 - k], &b = samples_[n - 1];
  d.known = true;
  d.window_s = b.t - a.t;
  d.rim_radius = b.rim_radius - a.rim_radius;
  d.depth = b.depth - a.depth;
  d.apparent_radius = b.apparent_radius - a.apparent_radius;
  d.apparent_volume = b.apparent_volume - a.apparent_volume;
  return d;
}

void CraterHistory::start(double interval, bool auto_end) {
  interval_ = interval;
  next_ = interval;
  auto_end_ = auto_end;
  rule_ = AutoEndRule{};
  samples_.clear();
  profile_r_.clear();
  profile_z_.clear();
}

void CraterHistory::record(double t, const CraterMetrics& c, const SurfaceProfile& profile, double kinetic_fraction,
                           double escaped_kinetic_fraction) {
  next_ += interval_;
  if (profile_r_.empty()) profile_r_ = profile.r;
  for (size_t b = 0; b < profile_r_.size(); ++b)
    profile_z_.push_back(b < profile.z.size() ? profile.z[b] : std::numeric_limits<double>::quiet_NaN());
  CraterSample s;
  s.t = t;
  if (c.found) {
    s.rim_radius = c.rim_radius;
    s.depth = c.depth;
    s.rim_height = c.rim_height;
    s.rim_found = 1.0;
    s.rim_radius_se = c.rim_radius_se;
    s.rim_located = c.rim_located ? 1.0 : 0.0;
    s.rim_radius_bin = c.rim_radius_bin;
    s.depth_bin = c.depth_bin;
  }
  s.kinetic_fraction = kinetic_fraction;
  s.escaped_kinetic_fraction = escaped_kinetic_fraction;
  if (c.apparent_found) {
    s.apparent_radius = c.apparent_radius;
    s.apparent_volume = c.apparent_volume;
  }
  samples_.push_back(s);
  if (auto_end_) rule_.check(t, s.apparent_volume, s.bedKinetic());
}

CsvTable CraterHistory::table() const {
  CsvTable t;
  t.columns = {"t_s", "rim_radius_m", "depth_m", "rim_height_m", "rim_found", "target_kinetic_fraction",
               "escaped_kinetic_fraction", "bed_kinetic_fraction", "apparent_radius_m", "apparent_volume_m3",
               "rim_radius_se_m", "rim_located", "rim_radius_bin_m", "depth_bin_m"};
  for (const auto& c : samples_)
    t.rows.push_back({c.t, c.rim_radius, c.depth, c.rim_height, c.rim_found, c.kinetic_fraction,
                      c.escaped_kinetic_fraction, c.bedKinetic(), c.apparent_radius, c.apparent_volume,
                      c.rim_radius_se, c.rim_located, c.rim_radius_bin, c.depth_bin});
  return t;
}

CsvTable CraterHistory::profileTable() const {
  CsvTable t;
  t.columns = {"t_s", "r_m", "z_surface_m"};
  const size_t nb = profile_r_.size();
  for (size_t s = 0; s < samples_.size() && nb > 0; ++s)
    for (size_t b = 0; b < nb && s * nb + b < profile_z_.size(); ++b)
      t.rows.push_back({samples_[s].t, profile_r_[b], profile_z_[s * nb + b]});
  return t;
}

void CraterHistory::save(BinaryWriter& w) const {
  w.put(interval_); w.put(next_); w.put(auto_end_); w.put(rule_); w.put(samples_);
  w.put(profile_r_); w.put(profile_z_);
}

void CraterHistory::load(BinaryReader& r) {
  r.get(interval_); r.get(next_); r.get(auto_end_); r.get(rule_); r.get(samples_);
  r.get(profile_r_); r.get(profile_z_);
}

}  // namespace crater
