#include "measure/crater_history.hpp"

#include <cmath>

namespace crater {

void AutoEndRule::check(double R, double d, double kinetic, double tolerance) {
  kinetic_fraction = kinetic;
  // Against the values at the start of the current window, so that slow growth accumulates.
  const bool same = last_R >= 0.0 && std::abs(R - last_R) <= tolerance && std::abs(d - last_d) <= tolerance;
  if (same) {
    ++stable;
  } else {
    stable = 0;
    last_R = R;
    last_d = d;
  }
  if (kinetic_fraction < kKineticFraction && stable >= kStableChecks) stopped = true;
}

void CraterHistory::start(double interval, bool auto_end) {
  interval_ = interval;
  next_ = interval;
  auto_end_ = auto_end;
  rule_ = AutoEndRule{};
  samples_.clear();
}

void CraterHistory::record(double t, const CraterMetrics& c, double kinetic_fraction, double escaped_kinetic_fraction,
                           double h) {
  next_ += interval_;
  const double R = c.found ? c.rim_radius : 0.0, d = c.found ? c.depth : 0.0;
  samples_.push_back({t, R, d, c.found ? c.rim_height : 0.0, c.found ? 1.0 : 0.0, kinetic_fraction,
                      escaped_kinetic_fraction});
  if (auto_end_) rule_.check(R, d, kinetic_fraction, 0.5 * h);
}

CsvTable CraterHistory::table() const {
  CsvTable t;
  t.columns = {"t_s", "rim_radius_m", "depth_m", "rim_height_m", "rim_found", "target_kinetic_fraction",
               "escaped_kinetic_fraction"};
  for (const auto& c : samples_)
    t.rows.push_back({c.t, c.rim_radius, c.depth, c.rim_height, c.rim_found, c.kinetic_fraction,
                      c.escaped_kinetic_fraction});
  return t;
}

void CraterHistory::save(BinaryWriter& w) const {
  w.put(interval_); w.put(next_); w.put(auto_end_); w.put(rule_); w.put(samples_);
}

void CraterHistory::load(BinaryReader& r) {
  r.get(interval_); r.get(next_); r.get(auto_end_); r.get(rule_); r.get(samples_);
}

}  // namespace crater
