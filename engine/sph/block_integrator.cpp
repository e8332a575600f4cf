#include "sph/block_integrator.hpp"

#include <algorithm>
#include <cmath>

#include "sph/integrator.hpp"
#include "sph/parallel_for.hpp"

namespace crater {

namespace {
constexpr int64_t kTicks = int64_t(1) << (BlockIntegrator::kMaxBin + 1);  ///< ticks per cycle
/// A bound of a particle's motion is trusted up to this fraction of half the skin: the margin
/// covers the bound's round-off, so that a particle under it cannot have left the list.
constexpr double kBoundMargin = 0.9;

/// Set a mark shared between threads: only ever 0 -> 1, so the marks do not depend on the
/// order the threads write them in.
inline void mark(uint8_t& flag) {
#pragma omp atomic write
  flag = 1;
}

/// The marked entries' indices, in index order.
void collect(const std::vector<uint8_t>& marks, std::vector<uint32_t>& list) {
  list.clear();
  for (size_t i = 0; i < marks.size(); ++i)
    if (marks[i]) list.push_back(uint32_t(i));
}

/// The bin of a step of len ticks (a power of two): len = kTicks / 2^bin.
uint8_t binOf(int64_t len) { return uint8_t(__builtin_ctzll(uint64_t(kTicks)) - __builtin_ctzll(uint64_t(len))); }
}  // namespace

int64_t BlockIntegrator::stepFor(double dt, int64_t t, int64_t limit) const {
  int64_t len = kTicks;
  while (len > 2 && double(len) * tick_ > dt) len /= 2;  // the largest power of two within dt
  len = std::min(len, limit);
  const int64_t align = t == 0 ? kTicks : (t & -t);     // the largest power of two dividing t
  return std::max<int64_t>(std::min(len, align), 2);
}

void BlockIntegrator::predictMotion(size_t i, int64_t t, const SolverConfig& cfg) {
  // The midpoint scheme's stages (integrator.cpp): to the midpoint with the rates at the step
  // start and the start velocity; beyond it with the midpoint rates and the midpoint velocity.
  const Particles& S = start_;
  if (!S.fixed[i]) {
    const int64_t k = t - t0_[i], half = len_[i] / 2;
    const double d = double(k) * tick_;
    const bool early = k <= half;
    const Vec3 v_pos = early ? S.v[i] : Vec3(S.v[i] + (double(half) * tick_) * r0_.dv[i]);
    view_.x[i] = S.x[i] + d * v_pos;
    view_.v[i] = S.v[i] + d * (early ? r0_ : r1_).dv[i];
  }
  Integrator::applyBoundaries(view_, i, cfg);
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
  V.visc_factor[i] = S.visc_factor[i] + d * r.dvisc_factor[i];
  Mat3 St = S.S[i] + d * r.dS[i];
  St = 0.5 * (St + St.transpose());
  St -= (St.trace() / 3.0) * Mat3::Identity();
  const Material& m = mats[V.material[i]];
  const double p = m.pressure(V.rho[i]);
  pressure_[i] = p;  // the evaluation's equation of state takes it from here
  radialReturn(St, m.yieldStrength(p));
  V.S[i] = St;
}

void BlockIntegrator::boundMotion(size_t i, const RateEvaluator& ev) {
  // Over its step the particle is at x0 + d v, d at most the step, v its start velocity or its
  // late half's (predictMotion). A mirror image is no farther from the reference (which is
  // inside the domain); a periodic wrap is, so a particle that may cross a periodic face is
  // checked too.
  const Particles& S = start_;
  double reach = 0.0;
  if (!S.fixed[i]) {
    const double half = double(len_[i] / 2) * tick_;
    reach = double(len_[i]) * tick_ * std::max(S.v[i].norm(), (S.v[i] + half * r0_.dv[i]).norm());
  }
  bool may = !ev.listBuilt(S.size()) ||
             ev.distanceFromReference(i, S.x[i]) + reach > kBoundMargin * ev.halfSkin(i);
  for (const GhostRule& g : ev.config().ghosts) {
    const double q = S.x[i][g.axis];
    if (g.kind == GhostRule::Periodic && (q - reach <= g.lo || q + reach >= g.hi)) may = true;
  }
  may_leave_[i] = may;
}

bool BlockIntegrator::movedFar(int64_t t, const RateEvaluator& ev) {
  if (!ev.listBuilt(len_.size())) return true;
  // The list of those that may have left: drop the ones a new step's bound has cleared.
  size_t keep = 0;
  for (uint32_t i : may_leave_list_) {
    if (may_leave_[i]) may_leave_list_[keep++] = i;
    else listed_[i] = 0;
  }
  may_leave_list_.resize(keep);
  const SolverConfig& cfg = ev.config();
  return parallelAny(keep, [&](size_t q) {
    const size_t i = may_leave_list_[q];
    predictMotion(i, t, cfg);
    return ev.movedFar(view_, i);
  });
}

void BlockIntegrator::listMayLeave() {
  may_leave_list_.clear();
  for (size_t i = 0; i < may_leave_.size(); ++i) {
    listed_[i] = may_leave_[i];
    if (may_leave_[i]) may_leave_list_.push_back(uint32_t(i));
  }
}

void BlockIntegrator::rebin(const std::vector<uint32_t>& starters) {
  for (uint32_t i : starters) {
    const uint8_t b = binOf(len_[i]);
    if (b != bin_[i]) {
      --occupancy_[bin_[i]];
      ++occupancy_[b];
      bin_[i] = b;
      members_[b].push_back(i);  // its entry in the old bin is dropped when that bin is next read
    }
    if (may_leave_[i] && !listed_[i]) {
      listed_[i] = 1;
      may_leave_list_.push_back(i);
    }
  }
}

bool BlockIntegrator::startSteps(int64_t t, const std::vector<uint32_t>& starters, const RateEvaluator& ev,
                                 bool wake) {
  new_len_.resize(len_.size());
  const bool woke = parallelAny(starters.size(), [&](size_t q) {
    const size_t i = starters[q];
    // Its own stable step, at most 4 times its neighbours' (their steps before this time: the
    // choice depends on no order).
    int64_t limit = kTicks;
    ev.forEachNeighbour(i, [&](size_t j) { limit = std::min(limit, 4 * len_[j]); });
    const int64_t len = stepFor(eval_.dt[i], t, limit);
    new_len_[i] = len;
    // Wake-up: a neighbour in the middle of a step more than 4 times longer cuts it here (from
    // the starters' side: only their neighbours can be woken; the mark is idempotent). No step
    // is longer than the cycle.
    bool some = false;
    if (!wake || 4 * len >= kTicks) return some;
    ev.forEachNeighbour(i, [&](size_t j) {
      if (!at_start_[j] && !at_mid_[j] && len_[j] > 4 * len) {
        mark(woken_[j]);
        some = true;
      }
    });
    return some;
  });
  parallelFor(starters.size(), [&](size_t q) {
    const size_t i = starters[q];
    start_.x[i] = view_.x[i];
    t0_[i] = t;
    len_[i] = new_len_[i];
    r0_.copyParticle(eval_, i);
    boundMotion(i, ev);
  });
  rebin(starters);
  if (woke) collect(woken_, woken_list_);
  return woke;
}

const std::vector<uint32_t>* BlockIntegrator::markNeeded(const std::vector<uint32_t>& which,
                                                         const RateEvaluator& ev) {
  // Marking more particles than needed changes no result (an unneeded particle's state is read
  // by no sum); when half of them are active, taking all is cheaper than finding the others.
  if (2 * which.size() >= len_.size()) return nullptr;
  needed_list_.clear();
  if (which.size() < kSerialBelow / 16) {  // a few: listed as they are marked
    auto add = [&](size_t j) {
      if (needed_[j]) return;
      needed_[j] = 1;
      needed_list_.push_back(uint32_t(j));
    };
    for (uint32_t i : which) {
      add(i);
      ev.forEachNeighbour(i, add);
    }
    return &needed_list_;
  }
  parallelFor(which.size(), [&](size_t q) {
    const size_t i = which[q];
    mark(needed_[i]);
    ev.forEachNeighbour(i, [&](size_t j) { mark(needed_[j]); });
  });
  collect(needed_, needed_list_);
  return &needed_list_;
}

void BlockIntegrator::count(const std::vector<uint32_t>& which) {
  long bins[kMaxBin + 1] = {};
  int64_t shortest = kTicks;
#pragma omp parallel for schedule(static) reduction(+ : bins[:kMaxBin + 1]) reduction(min : shortest) \
    if (which.size() >= kSerialBelow)
  for (size_t q = 0; q < which.size(); ++q) {
    const int64_t len = len_[which[q]];
    int bin = 0;
    while (bin < kMaxBin && (kTicks >> bin) > len) ++bin;
    ++bins[bin];
    shortest = std::min(shortest, len);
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
  bin_.resize(n);
  members_.resize(kMaxBin + 1);
  for (auto& m : members_) m.clear();
  occupancy_.assign(kMaxBin + 1, 0);
  for (size_t i = 0; i < n; ++i) {
    bin_[i] = binOf(len_[i]);
    members_[bin_[i]].push_back(uint32_t(i));
    ++occupancy_[bin_[i]];
  }
  now_ = 0;
  shortest_ = L;
  if (everyone_.size() != n) {
    everyone_.resize(n);
    for (size_t i = 0; i < n; ++i) everyone_[i] = uint32_t(i);
  }
  count(everyone_);
  at_mid_.assign(n, 0);
  at_start_.assign(n, 0);
  needed_.assign(n, 0);
  woken_.assign(n, 0);
  past_mid_.assign(n, 0);
  may_leave_.resize(n);
  listed_.resize(n);
  pressure_.resize(n);
  needed_list_.clear();
  woken_list_.clear();
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) boundMotion(i, ev);
  listMayLeave();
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

int64_t BlockIntegrator::nextStage() {
  // A particle's steps are aligned (stepFor), so its next stage is the first multiple of its
  // half step after the last stage: the next stage is the finest occupied bin's, and at it are
  // all the particles of every bin whose half step divides it.
  int finest = kMaxBin;
  while (finest > 0 && occupancy_[size_t(finest)] == 0) --finest;
  const int64_t h = (kTicks >> finest) / 2;
  const int64_t t = (now_ / h + 1) * h;
  now_ = t;
  mids_.clear();
  starts_.clear();
  active_.clear();
  if (t == kTicks) return t;
  for (int b = finest; b >= 0 && t % ((kTicks >> b) / 2) == 0; --b) {
    // The bin's list, without the entries of particles that have left it (or are listed twice).
    std::vector<uint32_t>& m = members_[size_t(b)];
    size_t keep = 0;
    for (uint32_t i : m) {
      if (bin_[i] != b || at_mid_[i] || at_start_[i]) continue;
      m[keep++] = i;
      if (past_mid_[i]) {
        at_start_[i] = 1;
        starts_.push_back(i);
      } else {
        at_mid_[i] = 1;
        mids_.push_back(i);
      }
    }
    m.resize(keep);
  }
  active_ = mids_;
  active_.insert(active_.end(), starts_.begin(), starts_.end());
  return t;
}

void BlockIntegrator::acceptStarts(const std::vector<uint32_t>& starters) {
  parallelFor(starters.size(), [&](size_t q) {
    const size_t i = starters[q];
    start_.v[i] = view_.v[i]; start_.rho[i] = view_.rho[i]; start_.u[i] = view_.u[i];
    start_.u_viscous[i] = view_.u_viscous[i]; start_.u_deviatoric[i] = view_.u_deviatoric[i];
    start_.visc_factor[i] = view_.visc_factor[i];
    start_.S[i] = view_.S[i];
    past_mid_[i] = 0;
  });
}

void BlockIntegrator::acceptMidpoints() {
  parallelFor(mids_.size(), [&](size_t q) {
    const size_t i = mids_[q];
    r1_.copyParticle(eval_, i);
    past_mid_[i] = 1;
  });
}

void BlockIntegrator::clearMarks() {
  for (uint32_t i : mids_) at_mid_[i] = 0;
  for (uint32_t i : starts_) at_start_[i] = 0;
  for (uint32_t i : woken_list_) at_start_[i] = woken_[i] = 0;
  for (uint32_t i : needed_list_) needed_[i] = 0;
  woken_list_.clear();
  needed_list_.clear();
}

void BlockIntegrator::wakeUp(int64_t t, RateEvaluator& ev, const std::vector<Material>& mats) {
  // The woken particles start a step here, from their predicted state, with its rates.
  const SolverConfig& cfg = ev.config();
  for (uint32_t i : needed_list_) needed_[i] = 0;
  const std::vector<uint32_t>* needed = markNeeded(woken_list_, ev);
  particle_evaluations += double(woken_list_.size());
  parallelFor(needed ? needed->size() : len_.size(), [&](size_t q) {
    const size_t i = needed ? (*needed)[q] : q;
    if (at_start_[i] || at_mid_[i]) return;  // the stage's own particles are where they are
    predictMotion(i, t, cfg);
    predictState(i, t, mats);
  });
  ev.evaluate(view_, eval_, woken_list_, needed, &pressure_);
  // Now the woken particles are the ones at a step start.
  for (uint32_t i : mids_) at_mid_[i] = 0;
  for (uint32_t i : starts_) at_start_[i] = 0;
  for (uint32_t i : woken_list_) at_start_[i] = 1;
  acceptStarts(woken_list_);
  startSteps(t, woken_list_, ev, false);  // a second wake-up waits for their neighbours' next start
  count(woken_list_);
}

double BlockIntegrator::cycle(Particles& P, RateEvaluator& ev, double dt_max) {
  const size_t n = P.size();
  const auto& mats = ev.materials();
  const SolverConfig& cfg = ev.config();
  // ---- the cycle's start: everyone synchronised, every rate evaluated ----
  const double L = beginCycle(P, ev, dt_max);
  // ---- the stages, in time order ----
  for (;;) {
    const int64_t t = nextStage();
    if (t == kTicks) {  // the cycle's end: every particle at the end of its step
#pragma omp parallel for schedule(static)
      for (size_t i = 0; i < n; ++i) {
        predictMotion(i, t, cfg);
        predictState(i, t, mats);
      }
      break;
    }
    if (movedFar(t, ev)) {
      // The new list from every particle where it is now.
#pragma omp parallel for schedule(static)
      for (size_t i = 0; i < n; ++i) predictMotion(i, t, cfg);
      ev.updateNeighbours(view_, true);
#pragma omp parallel for schedule(static)
      for (size_t i = 0; i < n; ++i) boundMotion(i, ev);
      listMayLeave();
    }
    // Only the active particles and their neighbours need their state now (the others' views
    // are brought up to date when they are needed).
    const std::vector<uint32_t>* needed = markNeeded(active_, ev);
    particle_evaluations += double(active_.size());
    parallelFor(needed ? needed->size() : n, [&](size_t q) {
      const size_t i = needed ? (*needed)[q] : q;
      predictMotion(i, t, cfg);
      predictState(i, t, mats);
    });
    ev.evaluate(view_, eval_, active_, needed, &pressure_);
    acceptMidpoints();
    if (on_step_ends) on_step_ends(double(t) * tick_, view_, r1_, starts_);
    acceptStarts(starts_);
    count(starts_);
    if (startSteps(t, starts_, ev, true)) wakeUp(t, ev, mats);
    clearMarks();
  }
  std::swap(P, view_);
  // The corrector rates of every particle's last step: its diagnostics (probes, peaks).
  r1_.dt_limit = L;
  return L;
}

}  // namespace crater
