#include "measure/energy_log.hpp"

#include <cmath>

namespace crater {

void EnergyLog::start(double interval, double wall_internal0, double stored0, double impact) {
  interval_ = interval;
  next_ = 0.0;
  wall0_ = wall_internal0;
  stored0_ = stored0;
  impact_ = impact;
  records_.clear();
}

void EnergyLog::record(const Particles& P, double g, double t, bool keep_cadence) {
  records_.push_back(energyBudget(P, g, t, wall0_));
  if (!keep_cadence) next_ += interval_;
}

double EnergyLog::error() const {
  if (records_.empty() || impact_ <= 0.0) return 0.0;
  const double e0 = records_.front().total();
  double err = 0.0;
  for (const auto& e : records_) err = std::max(err, std::abs(e.total() - e0));
  return err / impact_;
}

double EnergyLog::deficit() const {
  if (impact_ <= 0.0) return 0.0;
  double d = 0.0;
  for (const auto& e : records_) d = std::max(d, -(e.internal + e.boundary_work) - stored0_);
  return d / impact_;
}

CsvTable EnergyLog::table() const {
  CsvTable t;
  t.precision = 12;
  t.columns = {"t_s", "kinetic_J", "internal_J", "gravitational_J", "boundary_work_J", "total_J",
               "projectile_kinetic_J", "viscous_heat_J", "deviatoric_work_J"};
  for (const auto& e : records_)
    t.rows.push_back({e.t, e.kinetic, e.internal, e.gravitational, e.boundary_work, e.total(), e.projectile_kinetic,
                      e.viscous_heat, e.deviatoric_work});
  return t;
}

void EnergyLog::save(BinaryWriter& w) const {
  w.put(interval_); w.put(next_); w.put(wall0_); w.put(stored0_); w.put(impact_); w.put(records_);
}

void EnergyLog::load(BinaryReader& r) {
  r.get(interval_); r.get(next_); r.get(wall0_); r.get(stored0_); r.get(impact_); r.get(records_);
}

}  // namespace crater
