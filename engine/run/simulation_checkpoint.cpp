// The run's state in a checkpoint (io/checkpoint.hpp frames it): clock, timing, recorders and
// every particle field of the registry.
#include "io/checkpoint.hpp"
#include "run/simulation.hpp"
#include "version.hpp"

namespace crater {

void Simulation::saveCheckpoint(const std::string& file) const {
  crater::saveCheckpoint(file, {kCommit, scene_key_}, [&](BinaryWriter& w) { saveState(w); });
}

bool Simulation::loadCheckpoint(const std::string& file) {
  if (!crater::loadCheckpoint(file, {kCommit, scene_key_}, [&](BinaryReader& r) { loadState(r); })) return false;
  ev_.invalidate();
  ++attempts_;
  return true;
}

void Simulation::saveState(BinaryWriter& w) const {
  w.put(t_); w.put(steps_); w.put(settle_time_); w.put(wall_internal0_);
  w.put(segment_); w.put(settle_wall_); w.put(attempts_);
  w.put(wallTime());
  w.put(watch_);
  energy_.save(w);
  history_.save(w);
  w.put(initial_profile_.bin); w.put(initial_profile_.r); w.put(initial_profile_.z); w.put(initial_profile_.reach);
  P_.forEachField([&](size_t, const auto& a) { w.put(a); });
  diag_.save(w);
  w.put(block_.steps_per_bin);
  w.put(block_.particle_evaluations);
}

void Simulation::loadState(BinaryReader& r) {
  // Into copies first: a damaged file throws before anything of this run changes.
  Particles P;
  EnergyLog energy;
  CraterHistory history;
  ImpactDiagnostics diag = diag_;
  SurfaceProfile initial;
  double t, settle_time, wall_internal0, settle_wall, wall_before;
  long steps;
  int segment, attempts;
  RunWatch watch;
  r.get(t); r.get(steps); r.get(settle_time); r.get(wall_internal0);
  r.get(segment); r.get(settle_wall); r.get(attempts); r.get(wall_before);
  r.get(watch);
  energy.load(r);
  history.load(r);
  r.get(initial.bin); r.get(initial.r); r.get(initial.z); r.get(initial.reach);
  P.forEachField([&](size_t, auto& a) { r.get(a); });
  diag.load(r);
  std::vector<long> bins;
  double evaluations = 0.0;
  r.get(bins);
  r.get(evaluations);
  block_.steps_per_bin = bins;
  block_.particle_evaluations = evaluations;
  t_ = t; steps_ = steps; settle_time_ = settle_time; wall_internal0_ = wall_internal0;
  segment_ = segment; settle_wall_ = settle_wall; attempts_ = attempts; wall_before_ = wall_before;
  watch_ = watch;
  energy_ = std::move(energy);
  history_ = std::move(history);
  initial_profile_ = std::move(initial);
  P_ = std::move(P);
  diag_ = std::move(diag);
}

}  // namespace crater
