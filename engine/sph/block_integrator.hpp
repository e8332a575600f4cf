#pragma once
/// @file block_integrator.hpp
/// @brief Individual time steps (numerics.time_steps = "individual"): each particle advances
/// with its own step L / 2^k in a cycle of length L, by the same midpoint predictor-corrector
/// as the global scheme (integrator.hpp), whose stages now happen at each particle's own times.
///
/// A cycle starts with every particle synchronised and its rates evaluated. Each particle takes
/// the largest power-of-two step within its own stable step (Courant with |div v|, viscous,
/// force: RateEvaluator), at most 4 times the smallest of its neighbours' (Saitoh & Makino
/// 2009), aligned so that steps tile the cycle. Between its stages a particle's state is
/// predicted to the current time from its last rates (first order, as the midpoint predictor
/// itself), so that its neighbours' sums see it where it is; the equation of state, the stress
/// rate and the yield return act on its own stages. A particle that starts a step 4 times
/// shorter than a neighbour's wakes that neighbour: its step is cut at the current time (its
/// predicted state becomes its state) and it starts a short one, so that a shock entering a
/// quiet region meets particles that step as fast as it. At the end of a cycle every particle is
/// synchronised again: the energy budget, the diagnostics and the checkpoints happen there.
/// A stage costs what its particles cost: the bins list who is at it, only the needed
/// particles (the active ones and their neighbours) are predicted, and the neighbour list is
/// checked exactly for the particles a bound of their motion since the last rebuild does not
/// clear, so that it is rebuilt at the same stages as if every particle were checked.
/// Deterministic: the stages, the bins and the wake-ups follow from the state alone; every loop
/// is a gather, an exact reduction (min, or, integer sums) or sets marks 0 -> 1 from several
/// threads (a set: the same in any order), so any thread count gives the same run.
#include <cstdint>
#include <functional>
#include <vector>

#include "sph/rates.hpp"

namespace crater {

class BlockIntegrator {
 public:
  /// Bins 0 .. kMaxBin: the shortest step is L / 2^kMaxBin (steps shrink within a cycle).
  static constexpr int kMaxBin = 20;
  /// A cycle spans at most 2^kCycleBins of its start's shortest step.
  static constexpr int kCycleBins = 8;

  /// Advance P by one cycle of length at most dt_max; returns the cycle's length.
  double cycle(Particles& P, RateEvaluator& ev, double dt_max);
  /// Each particle's rates of its last corrector stage (for diagnostics).
  const Rates& lastRates() const { return r1_; }
  /// The shortest particle step of the last cycle [s].
  double shortestStep() const { return shortest_; }

  /// Called at each stage inside a cycle with the particles that end one of their steps there
  /// (`finished`, a list), at `dt` after the cycle's start: their state (in `P`, the current
  /// view) and their step's corrector rates. The cycle's end, where all are synchronised, is not
  /// included.
  std::function<void(double dt, const Particles& P, const Rates& r, const std::vector<uint32_t>& finished)>
      on_step_ends;

  /// Particle steps taken per bin, over all cycles.
  std::vector<long> steps_per_bin;
  /// Rate evaluations, counted in particles (the work).
  double particle_evaluations = 0.0;

 private:
  // State of the current cycle, per particle.
  Particles start_;          ///< state at the start of its current step
  Particles view_;           ///< the particles at the current time (the sums' input; see cycle())
  Rates r0_, r1_, eval_;     ///< rates at the step start, at the midpoint; the last evaluation
  std::vector<int64_t> t0_;  ///< start of its step [ticks]
  std::vector<int64_t> len_; ///< length of its step [ticks]
  std::vector<uint8_t> at_mid_, at_start_, needed_;  ///< at the current stage (reset after it)
  std::vector<uint8_t> woken_;     ///< startSteps: cut by a starting neighbour's shorter step
  std::vector<uint8_t> past_mid_;  ///< its midpoint stage is done
  std::vector<uint8_t> bin_;       ///< its bin: its step is 2^(kMaxBin + 1 - bin) ticks
  /// Per bin: its particles (and entries of some that have left it since: bin_ tells).
  std::vector<std::vector<uint32_t>> members_;
  std::vector<size_t> occupancy_;  ///< particles per bin
  int64_t now_ = 0;                ///< the last stage [ticks]
  /// Its motion over its current step may take it past half the neighbour list's skin: checked
  /// exactly at every stage (the others cannot have left it; boundMotion).
  std::vector<uint8_t> may_leave_, listed_;  ///< listed_: in may_leave_list_
  std::vector<uint32_t> may_leave_list_;
  std::vector<int64_t> new_len_;   ///< startSteps: the starters' new steps [ticks]
  std::vector<double> pressure_;   ///< the pressure at its predicted density (predictState)
  // The current stage's particles, in index order.
  std::vector<uint32_t> mids_, starts_, active_, needed_list_, woken_list_, everyone_;
  double tick_ = 0.0;        ///< L / 2^(kMaxBin + 1) [s]
  double shortest_ = 0.0;

  /// Particle i at tick t of its step (its midpoint or end state when t is one): its position
  /// and velocity (inside the domain's boundaries), and its density, energies and stress (with
  /// the yield return).
  void predictMotion(size_t i, int64_t t, const SolverConfig& cfg);
  void predictState(size_t i, int64_t t, const std::vector<Material>& mats);
  /// may_leave_[i] from a bound of particle i's distance from its neighbour-list reference over
  /// its current step.
  void boundMotion(size_t i, const RateEvaluator& ev);
  /// needed_list_: the listed particles and their neighbours (or all, when most are active).
  /// Returns needed_list_, or null for all.
  const std::vector<uint32_t>* markNeeded(const std::vector<uint32_t>& which, const RateEvaluator& ev);
  /// The step (ticks) of a particle starting at tick t with stable step dt: a power of two,
  /// at most `limit`, dividing t (aligned), within the cycle.
  int64_t stepFor(double dt, int64_t t, int64_t limit) const;
  /// The listed particles start a step at tick t (at_start_ marks them): their rates are in
  /// eval_; choose their steps and, when `wake`, find the neighbours that step more than 4 times
  /// longer (woken_list_). True when some must wake.
  bool startSteps(int64_t t, const std::vector<uint32_t>& starters, const RateEvaluator& ev, bool wake);
  /// Count the steps the listed particles start (steps_per_bin, shortest_).
  void count(const std::vector<uint32_t>& which);
  /// The cycle's start: every rate at the synchronised state, the cycle length L (returned) and
  /// each particle's step from its own limit and its neighbours'.
  double beginCycle(Particles& P, RateEvaluator& ev, double dt_max);
  /// No particle's step more than 4x its neighbours' (Saitoh and Makino 2009).
  void limitByNeighbours(const RateEvaluator& ev);
  /// The next stage time (ticks) and who is at it: mids_ and starts_ (and their marks).
  int64_t nextStage();
  /// Some particle has left the neighbour list's skin by tick t (exact: those that may have).
  bool movedFar(int64_t t, const RateEvaluator& ev);
  /// may_leave_list_ from the marks of every particle.
  void listMayLeave();
  /// The starters' new bins (members_, occupancy_) and their marks of may_leave_.
  void rebin(const std::vector<uint32_t>& starters);
  /// The particles at a midpoint keep its rates; those at a step start begin the next step.
  void acceptMidpoints();
  void acceptStarts(const std::vector<uint32_t>& starters);
  /// Particles woken by a neighbour's shorter step start one here.
  void wakeUp(int64_t t, RateEvaluator& ev, const std::vector<Material>& mats);
  /// The stage is over: its marks back to 0.
  void clearMarks();
};

}  // namespace crater
