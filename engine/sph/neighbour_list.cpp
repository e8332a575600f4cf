// The neighbour list of the pair loop (RateEvaluator, rates.hpp): ghost particles for mirror
// planes and periodic sides, the cell grid's sorted order, a Verlet list with a skin, rebuilt
// when any particle has moved more than half the skin.
#include <algorithm>
#include <cmath>

#include "sph/rates.hpp"

namespace crater {

namespace {
/// The rows laid end to end in row order (flat), row r at flat[start[r] .. start[r + 1]).
void flatten(const std::vector<std::vector<uint32_t>>& rows, std::vector<uint32_t>& start,
             std::vector<uint32_t>& flat) {
  start.assign(rows.size() + 1, 0);
  for (size_t r = 0; r < rows.size(); ++r) start[r + 1] = start[r] + uint32_t(rows[r].size());
  flat.resize(start.back());
#pragma omp parallel for schedule(static)
  for (size_t r = 0; r < rows.size(); ++r) std::copy(rows[r].begin(), rows[r].end(), flat.begin() + start[r]);
}
}  // namespace

void RateEvaluator::indexGhostSlots(size_t n) {
  // Each real particle's ghost slots, in slot order (refreshed with it when only some states are
  // packed: packSome).
  ghost_start_.assign(n + 1, 0);
  for (size_t g = 0; g < ghosts_.size(); ++g) ++ghost_start_[ghosts_[g].src + 1];
  for (size_t i = 0; i < n; ++i) ghost_start_[i + 1] += ghost_start_[i];
  ghost_slots_.resize(ghosts_.size());
  std::vector<uint32_t> fill(ghost_start_.begin(), ghost_start_.end() - 1);
  for (size_t k = 0; k < packed_src_.size(); ++k)
    if (packed_src_[k] >= n) ghost_slots_[fill[ghosts_[packed_src_[k] - n].src]++] = uint32_t(k);
}

NeighbourData RateEvaluator::ghostData(const Ghost& g) const {
  NeighbourData m = data_[g.src];
  if (g.flip_x) { m.x = -m.x; m.vx = -m.vx; m.T[3] = -m.T[3]; m.T[4] = -m.T[4]; }
  if (g.flip_y) { m.y = -m.y; m.vy = -m.vy; m.T[3] = -m.T[3]; m.T[5] = -m.T[5]; }
  if (g.flip_z) { m.z = -m.z; m.vz = -m.vz; m.T[4] = -m.T[4]; m.T[5] = -m.T[5]; }
  m.x += g.shift_x;
  m.y += g.shift_y;
  m.z += g.shift_z;
  if (cfg_.geometry == Geometry::RZ) m.ir = 1.0 / std::max(std::fabs(m.x), cfg_.axisRadius());
  return m;
}

bool RateEvaluator::needsRebuild(const Particles& P) const {
  if (x_ref_.size() != P.size()) return true;
  bool moved = false;
#pragma omp parallel for schedule(static) reduction(|| : moved)
  for (size_t i = 0; i < P.size(); ++i)
    if ((P.x[i] - x_ref_[i]).squaredNorm() > moved_lim2_[i]) moved = true;
  return moved;
}

double RateEvaluator::searchReach(double h_i) const {
  return (cfg_.support * (1.0 + GaussianKernel::kTieTolerance) + kSkin) * 0.5 * (h_i + h_max_);
}

std::vector<Vec3> RateEvaluator::makeGhosts(const Particles& P, double reach) {
  const size_t n = P.size();
  // Ghosts of the particles within reach of a boundary. Rules apply in order to real
  // particles and to the ghosts of earlier rules, so two planes also give the corner images.
  // Mirror planes sit at 0 (r-z axis, 3d symmetry planes) or, in z, at a slip floor's face.
  ghosts_.clear();
  std::vector<Vec3> pos(P.x.begin(), P.x.end());
  for (const GhostRule& g : cfg_.ghosts) {
    const size_t n_now = pos.size();
    for (size_t k = 0; k < n_now; ++k) {
      const double q = pos[k][g.axis];
      Ghost base = k < n ? Ghost{uint32_t(k), false, false, false, 0.0, 0.0, 0.0} : ghosts_[k - n];
      if (g.kind == GhostRule::Mirror || g.kind == GhostRule::MirrorUpper) {
        const double plane = g.kind == GhostRule::Mirror ? g.lo : g.hi;
        if (std::abs(q - plane) >= reach) continue;
        // Image 2 plane - x: the flip is applied before the shift (ghostData).
        Ghost m = base;
        if (g.axis == 0) { m.flip_x = !m.flip_x; m.shift_x = 2.0 * plane - m.shift_x; }
        else if (g.axis == 1) { m.flip_y = !m.flip_y; m.shift_y = 2.0 * plane - m.shift_y; }
        else { m.flip_z = !m.flip_z; m.shift_z = 2.0 * plane - m.shift_z; }
        Vec3 p = pos[k];
        p[g.axis] = 2.0 * plane - p[g.axis];
        ghosts_.push_back(m);
        pos.push_back(p);
      } else {
        const double L = g.hi - g.lo;
        for (int side = -1; side <= 1; side += 2) {
          if (side < 0 ? (q - g.lo >= reach) : (g.hi - q > reach)) continue;
          Ghost m = base;
          const double s = side < 0 ? L : -L;
          (g.axis == 0 ? m.shift_x : m.shift_y) += s;
          Vec3 p = pos[k];
          p[g.axis] += s;
          ghosts_.push_back(m);
          pos.push_back(p);
        }
      }
    }
  }
  return pos;
}

void RateEvaluator::rebuild(const Particles& P) {
  ++rebuilds_;
  const size_t n = P.size();
  // Each particle's skin in its own h; a pair is a candidate within (support + skin) h_ab, and
  // stays valid while each has moved less than half its own skin (their sum is kSkin h_ab).
  hmove_.resize(n);
  moved_lim2_.resize(n);
  h_max_ = cfg_.h;
  for (size_t i = 0; i < n; ++i) {
    hmove_[i] = smoothingLength(P, i);
    moved_lim2_[i] = std::pow(0.5 * kSkin * hmove_[i], 2);
    h_max_ = std::max(h_max_, hmove_[i]);
  }
  // The ghosts and the grid's cells at the widest pair's reach (the uniform one: h_max = h).
  const double reach = cfg_.variable_h ? searchReach(h_max_) : kernel_.radius() + kSkin * cfg_.h;
  x_ref_ = P.x;
  std::vector<Vec3> pos = makeGhosts(P, reach);
  // Variable h: cells at the finest pair's reach, each particle searching as wide as it needs.
  grid_.build(pos, kernel_.radius() + kSkin * cfg_.h, cfg_.geometry == Geometry::RZ);
  const size_t total = pos.size();
  packed_src_.resize(total);
  std::vector<uint32_t> slot_of(total);
  real_slots_.clear();
  for (size_t k = 0; k < total; ++k) {
    packed_src_[k] = grid_.original(k);
    slot_of[grid_.original(k)] = uint32_t(k);
    if (grid_.original(k) < n) real_slots_.push_back(uint32_t(k));
  }
  if (cfg_.variable_h) buildHClasses(pos, cfg_.geometry == Geometry::RZ);
  // Candidate lists in the grid's fixed order (sorted slot order within each row).
  const double reach2 = reach * reach;
  std::vector<std::vector<uint32_t>> lists(real_slots_.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (size_t r = 0; r < real_slots_.size(); ++r) {
    const uint32_t ki = real_slots_[r];
    auto& L = lists[r];
    if (cfg_.variable_h) {  // its own search, class by class
      addVariableCandidates(ki, pos, slot_of, L);
      continue;
    }
    const Vec3& xi = pos[packed_src_[ki]];
    // The cell of ki: find it from the grid (cellStart is monotone, so binary search).
    size_t lo = 0, hi = grid_.cellCount();
    while (hi - lo > 1) {
      const size_t mid = (lo + hi) / 2;
      if (grid_.cellStart(mid) <= ki) lo = mid; else hi = mid;
    }
    while (grid_.cellStart(lo + 1) <= ki) ++lo;
    CellGrid::Ranges ranges;
    const int nr = grid_.neighbourRanges(lo, ranges);
    for (int q = 0; q < nr; ++q)
      for (uint32_t kj = ranges[q].begin; kj < ranges[q].end; ++kj) {
        if (kj == ki) continue;
        if ((pos[packed_src_[kj]] - xi).squaredNorm() < reach2) L.push_back(kj);
      }
  }
  row_of_.assign(n, 0);
  for (size_t r = 0; r < real_slots_.size(); ++r) row_of_[packed_src_[real_slots_[r]]] = uint32_t(r);
  indexGhostSlots(n);
  flatten(lists, list_start_, list_);
}

void RateEvaluator::buildHClasses(const std::vector<Vec3>& pos, bool flat_y) {
  const size_t n = hmove_.size(), total = pos.size();
  h_point_.resize(total);
  double h_min = h_max_;
  for (size_t o = 0; o < total; ++o) {
    h_point_[o] = hmove_[o < n ? o : ghosts_[o - n].src];
    h_min = std::min(h_min, h_point_[o]);
  }
  // Class k: h in [h_min 2^k, h_min 2^(k+1)).
  auto classOf = [&](double h) { return size_t(std::max(0.0, std::floor(std::log2(h / h_min)))); };
  h_classes_.assign(classOf(h_max_) + 1, HClass{});
  for (size_t o = 0; o < total; ++o) {
    HClass& c = h_classes_[classOf(h_point_[o])];
    c.members.push_back(uint32_t(o));
    c.h_max = std::max(c.h_max, h_point_[o]);
  }
  const double per_h = cfg_.support * (1.0 + GaussianKernel::kTieTolerance) + kSkin;
  std::vector<Vec3> sub;
  for (HClass& c : h_classes_) {
    if (c.members.empty()) continue;
    sub.resize(c.members.size());
    for (size_t k = 0; k < sub.size(); ++k) sub[k] = pos[c.members[k]];
    c.grid.build(sub, per_h * c.h_max, flat_y);  // its own pairs: the uniform search's window
  }
}

void RateEvaluator::addVariableCandidates(uint32_t ki, const std::vector<Vec3>& pos,
                                          const std::vector<uint32_t>& slot_of, std::vector<uint32_t>& L) const {
  // Candidates j of particle i within (support + skin) h_ab; the reach is symmetric in the
  // pair, so both rows hold the pair or neither does. Each class is searched as wide as its
  // coarsest member needs; the list then sorted into slot order, the order of a single grid's
  // sweep, so that the pair sums add in the same order as with one grid.
  const double per_h = cfg_.support * (1.0 + GaussianKernel::kTieTolerance) + kSkin;
  const uint32_t oi = packed_src_[ki];
  const Vec3& xi = pos[oi];
  const double hi = h_point_[oi];
  thread_local std::vector<CellGrid::Range> ranges;
  for (const HClass& c : h_classes_) {
    if (c.members.empty()) continue;
    c.grid.neighbourRanges(c.grid.cellOf(xi), per_h * 0.5 * (hi + c.h_max), ranges);
    for (const CellGrid::Range& q : ranges)
      for (uint32_t k = q.begin; k < q.end; ++k) {
        const uint32_t o = c.members[c.grid.original(k)];
        if (o == oi) continue;
        const double reach = per_h * 0.5 * (hi + h_point_[o]);
        if ((pos[o] - xi).squaredNorm() < reach * reach) L.push_back(slot_of[o]);
      }
  }
  std::sort(L.begin(), L.end());
}

}  // namespace crater
