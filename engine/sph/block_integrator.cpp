#include "sph/block_integrator.hpp"

#include <algorithm>
#include <cmath>

#include "sph/integrator.hpp"

namespace crater {

namespace {
constexpr int64_t kTicks = int64_t(1) << (BlockIntegrator::kMaxBin + 1);  ///< ticks per cycle

/// How many entries are marked (an integer sum: the same in any order).
size_t countMarked(const std::vector<uint8_t>& v) {
  size_t c = 0;
#pragma omp parallel for schedule(static) reduction(+ : c)
  for (size_t i = 0; i < v.size(); ++i) c += v[i];
  return c;
}

/// Set a mark shared between threads: only ever 0 -> 1, so the marks do not depend on the
/// order the threads write them in.
inline void mark(uint8_t& flag) {
#pragma omp atomic write
  flag = 1;
}
}  // namespace

int64_t BlockIntegrator::stepFor(double dt, int64_t t, int64_t limit) const {
  int64_t len = kTicks;
  while (len > 2 && double(len) * tick_ > dt) len /= 2;  // the largest power of two within dt
  len = std::min(len, limit);
  const int64_t align = t == 0 ? kTicks : (t & -t);     // the largest power of two dividing t
  return std::max<int64_t>(std::min(len, align), 2);
}

void BlockIntegrator::predictMotion(size_t i, int64_t t) {
  // The midpoint scheme's stages (integrator.cpp): to the midpoint with the rates at the step
  // start and the start velocity; beyond it with the midpoint rates and the midpoint velocity.
  const Particles& S = start_;
  if (S.fixed[i]) return;
  const int64_t k = t - t0_[i], half = len_[i] / 2;
  const double d = double(k) * tick_;
  const bool early = k <= half;
  const Vec3 v_pos = early ? S.v[i] : Vec3(S.v[i] + (double(half) * tick_) * r0_.dv[i]);
  view_.x[i] = S.x[i] + d * v_pos;
  view_.v[i] = S.v[i] + d * (early ? r0_ : r1_).dv[i];
}

void BlockIntegrator::predictState(size_t i, int64_t t, const std::vector<Material>& mats) {
  const int64_t k = t - t0_[i];
  const double d = double(k) * tick_;
  const Rates& r = k <= len_[i] / 2 ? r0_ : r1_;
  const Particles& S = start_;
  Particles& V = view_;
  V.rho[i] = S.rho[i] + d * r.drho[i];
  V.u[i] = S.u[i] + d * r.du[i];
  V.u_viscous[i] = S.u_viscous[i] + d * r.du_viscous[i];
  V.u_deviatoric[i] = S.u_deviatoric[i] + d * r.du_deviatoric[i];
  Mat3 St = S.S[i] + d * r.dS[i];
  St = 0.5 * (St + St.transpose());
  St -= (St.trace() / 3.0) * Mat3::Identity();
  const Material& m = mats[V.material[i]];
  radialReturn(St, m.yieldStrength(m.pressure(V.rho[i])));
  V.S[i] = St;
}

bool BlockIntegrator::startSteps(int64_t t, const RateEvaluator& ev) {
  const size_t n = start_.size();
  new_len_.resize(n);
  std::fill(active_.begin(), active_.end(), 0);
  bool woke = false;
#pragma omp parallel for schedule(static) reduction(|| : woke)
  for (size_t i = 0; i < n; ++i) {
    if (!at_start_[i]) continue;
    // Its own stable step, at most 4 times its neighbours' (their steps before this time: the
    // choice depends on no order).
    int64_t limit = kTicks;
    ev.forEachNeighbour(i, [&](size_t j) { limit = std::min(limit, 4 * len_[j]); });
    const int64_t len = stepFor(eval_.dt[i], t, limit);
    new_len_[i] = len;
    // Wake-up: a neighbour in the middle of a step more than 4 times longer cuts it here (from
    // the starters' side: only their neighbours can be woken; the mark is idempotent).
    ev.forEachNeighbour(i, [&](size_t j) {
      if (!at_start_[j] && !at_mid_[j] && len_[j] > 4 * len) {
        mark(active_[j]);
        woke = true;
      }
    });
  }
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i)
    if (at_start_[i]) {
      start_.x[i] = view_.x[i];
      t0_[i] = t;
      len_[i] = new_len_[i];
      r0_.dv[i] = eval_.dv[i]; r0_.drho[i] = eval_.drho[i]; r0_.du[i] = eval_.du[i];
      r0_.du_viscous[i] = eval_.du_viscous[i]; r0_.du_deviatoric[i] = eval_.du_deviatoric[i]; r0_.dS[i] = eval_.dS[i];
    }
  return woke;
}

size_t BlockIntegrator::markNeeded(const RateEvaluator& ev) {
  const size_t n = active_.size();
  const size_t active = countMarked(active_);
  // Marking more particles than needed changes no result (an unneeded particle's state is read
  // by no sum); when half of them are active, marking all is cheaper than finding the others.
  if (2 * active >= n) {
    needed_.assign(n, 1);
    return active;
  }
  needed_.assign(n, 0);
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i)
    if (active_[i]) {
      mark(needed_[i]);
      ev.forEachNeighbour(i, [&](size_t j) { mark(needed_[j]); });
    }
  return active;
}

void BlockIntegrator::count(const std::vector<uint8_t>& which, size_t n) {
  long bins[kMaxBin + 1] = {};
  int64_t shortest = kTicks;
#pragma omp parallel for schedule(static) reduction(+ : bins[:kMaxBin + 1]) reduction(min : shortest)
  for (size_t i = 0; i < n; ++i) {
    if (!which[i]) continue;
    int bin = 0;
    while (bin < kMaxBin && (kTicks >> bin) > len_[i]) ++bin;
    ++bins[bin];
    shortest = std::min(shortest, len_[i]);
  }
  for (int b = 0; b <= kMaxBin; ++b) steps_per_bin[size_t(b)] += bins[b];
  shortest_ = std::min(shortest_, double(shortest) * tick_);
}

double BlockIntegrator::beginCycle(Particles& P, RateEvaluator& ev, double dt_max) {
  const size_t n = P.size();
  steps_per_bin.resize(kMaxBin + 1, 0);
  ev.evaluate(P, r0_);
  particle_evaluations += double(n);
  double longest = 0.0;
  for (size_t i = 0; i < n; ++i) longest = std::max(longest, r0_.dt[i]);
  // The cycle: the shortest particle step times the largest power of two that stays within the
  // longest (at most 2^kCycleBins): the shortest steps lose nothing to the power-of-two bins,
  // and a nearly uniform state steps as the global scheme does, all in one bin.
  int bins = 0;
  while (bins < kCycleBins && r0_.dt_limit * double(int64_t(2) << bins) <= longest) ++bins;
  const double L = std::min(dt_max, r0_.dt_limit * double(int64_t(1) << bins));
  tick_ = L / double(kTicks);
  start_ = P;
  // The view takes the state for the cycle (P is not read again until it gets it back).
  std::swap(view_, P);
  r1_ = r0_;
  t0_.assign(n, 0);
  len_.assign(n, kTicks);
  for (size_t i = 0; i < n; ++i) len_[i] = stepFor(r0_.dt[i], 0, kTicks);
  limitByNeighbours(ev);
  shortest_ = L;
  at_start_.assign(n, 1);
  count(at_start_, n);
  active_.assign(n, 0);
  at_mid_.assign(n, 0);
  past_mid_.assign(n, 0);
  return L;
}

void BlockIntegrator::limitByNeighbours(const RateEvaluator& ev) {
  // To a fixed point, each pass from the previous one's steps.
  const size_t n = len_.size();
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int64_t> next = len_;
#pragma omp parallel for schedule(static) reduction(|| : changed)
    for (size_t i = 0; i < n; ++i) {
      ev.forEachNeighbour(i, [&](size_t j) { next[i] = std::min(next[i], 4 * len_[j]); });
      if (next[i] != len_[i]) changed = true;
    }
    len_.swap(next);
  }
}

int64_t BlockIntegrator::nextStage(const RateEvaluator& ev, bool& moved) {
  const size_t n = len_.size();
  int64_t t = kTicks;
#pragma omp parallel for schedule(static) reduction(min : t)
  for (size_t i = 0; i < n; ++i) t = std::min(t, t0_[i] + (past_mid_[i] ? len_[i] : len_[i] / 2));
  // One pass: who is at a stage, every particle's motion to t inside the domain, and whether the
  // neighbour list still covers them.
  const SolverConfig& cfg = ev.config();
  bool far = false;
#pragma omp parallel for schedule(static) reduction(|| : far)
  for (size_t i = 0; i < n; ++i) {
    at_mid_[i] = !past_mid_[i] && t == t0_[i] + len_[i] / 2;
    at_start_[i] = past_mid_[i] && t == t0_[i] + len_[i];
    active_[i] = at_mid_[i] || at_start_[i];
    predictMotion(i, t);
    Integrator::applyBoundaries(view_, i, cfg);
    if (ev.movedFar(view_, i)) far = true;
  }
  moved = far;
  return t;
}

void BlockIntegrator::acceptStarts() {
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < at_start_.size(); ++i)
    if (at_start_[i]) {
      start_.v[i] = view_.v[i]; start_.rho[i] = view_.rho[i]; start_.u[i] = view_.u[i];
      start_.u_viscous[i] = view_.u_viscous[i]; start_.u_deviatoric[i] = view_.u_deviatoric[i];
      start_.S[i] = view_.S[i];
      past_mid_[i] = 0;
    }
}

void BlockIntegrator::acceptMidpoints() {
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < at_mid_.size(); ++i)
    if (at_mid_[i]) {
      r1_.dv[i] = eval_.dv[i]; r1_.drho[i] = eval_.drho[i]; r1_.du[i] = eval_.du[i];
      r1_.du_viscous[i] = eval_.du_viscous[i]; r1_.du_deviatoric[i] = eval_.du_deviatoric[i];
      r1_.dS[i] = eval_.dS[i];
      past_mid_[i] = 1;
    }
}

void BlockIntegrator::wakeUp(int64_t t, RateEvaluator& ev, const std::vector<Material>& mats) {
  // The woken particles start a step here, from their predicted state, with its rates.
  const size_t n = len_.size();
  particle_evaluations += double(markNeeded(ev));
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i)
    if (needed_[i] && !at_start_[i] && !at_mid_[i]) predictState(i, t, mats);
  ev.evaluate(view_, eval_, active_, needed_);
  std::swap(at_start_, active_);
  acceptStarts();
  std::fill(at_mid_.begin(), at_mid_.end(), 0);
  startSteps(t, ev);  // their steps (a second wake-up waits for their neighbours' next start)
  count(at_start_, n);
}

double BlockIntegrator::cycle(Particles& P, RateEvaluator& ev, double dt_max) {
  const size_t n = P.size();
  const auto& mats = ev.materials();
  // ---- the cycle's start: everyone synchronised, every rate evaluated ----
  const double L = beginCycle(P, ev, dt_max);
  // ---- the stages, in time order ----
  for (;;) {
    bool moved = false;
    const int64_t t = nextStage(ev, moved);
    if (t == kTicks) {  // the cycle's end: every particle at the end of its step
#pragma omp parallel for schedule(static)
      for (size_t i = 0; i < n; ++i) predictState(i, t, mats);
      break;
    }
    // Only the active particles and their neighbours need their state now (the others' views
    // are brought up to date when they are needed).
    ev.updateNeighbours(view_, moved);
    particle_evaluations += double(markNeeded(ev));
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < n; ++i)
      if (needed_[i]) predictState(i, t, mats);
    ev.evaluate(view_, eval_, active_, needed_);
    acceptMidpoints();
    if (on_step_ends) on_step_ends(double(t) * tick_, view_, r1_, at_start_);
    acceptStarts();
    count(at_start_, n);
    if (startSteps(t, ev)) wakeUp(t, ev, mats);
  }
  std::swap(P, view_);
  // The corrector rates of every particle's last step: its diagnostics (probes, peaks).
  r1_.dt_limit = L;
  return L;
}

}  // namespace crater
