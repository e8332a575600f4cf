#pragma once
/// @file rates.hpp
/// @brief The right-hand side of the balance laws of docs/model.md section 1 in one fused,
/// gather-style pair loop: each particle sums its own neighbours in the cell grid's fixed
/// order, so the result does not depend on the thread count.
#include <vector>

#include "sph/cell_grid.hpp"
#include "sph/kernel.hpp"
#include "materials/material.hpp"
#include "sph/particles.hpp"
#include "sph/solver_config.hpp"

namespace crater {

/// What a neighbour contributes, packed in the grid's sorted order.
struct NeighbourData {
  double x, y, z, vx, vy, vz;
  double m;      ///< SPH mass (rz: ring mass / (2 pi r))
  double V;      ///< m / rho
  double rho;
  double c;      ///< bulk sound speed (artificial viscosity)
  double cs;     ///< signal speed of the time step (the projectile's P-wave, the sand's floored c)
  double pr;     ///< p / rho^2
  double vf;     ///< viscosity factor alpha_i / alpha (1 with the published scheme)
  double h;      ///< smoothing length (SolverConfig::h unless variable_h)
  double T[6];   ///< sigma / rho^2: xx, yy, zz, xy, xz, yz
  double body;   ///< Body, as a number (the tensionless contact's test of a pair across bodies)
  double ir;     ///< rz: 1 / max(|x|, axis radius), the regularised inverse ring radius; 3d: 1
};

struct PairSums;
class NeighbourSet;

/// Per-particle quantities of the equation of state at the current density.
struct EosState {
  std::vector<double> p, c, c_signal, G;
};

class RateEvaluator {
 public:
  RateEvaluator(SolverConfig cfg, std::vector<Material> materials);

  /// Compute all rates and the stable time step for a state.
  void evaluate(const Particles& P, Rates& out);
  /// The rates of the listed `active` particles only (individual time steps); the others'
  /// entries of `out` are left as they were. Only the `needed` particles' states enter the sums:
  /// the active ones and every neighbour of theirs (updateNeighbours first, then
  /// forEachNeighbour, gives them); null: every particle's. `pressure`, when given, holds the
  /// pressure at each of those particles' densities (computed by the caller). The list is not
  /// checked again: P's positions must be those updateNeighbours saw.
  void evaluate(const Particles& P, Rates& out, const std::vector<uint32_t>& active,
                const std::vector<uint32_t>* needed, const std::vector<double>* pressure = nullptr);
  /// Rebuild the neighbour list if some particle has moved more than half the skin.
  void updateNeighbours(const Particles& P) {
    if (needsRebuild(P)) rebuild(P);
  }
  /// The same, told whether some particle has moved (movedFar of each, found by the caller in a
  /// pass of its own).
  void updateNeighbours(const Particles& P, bool moved) {
    if (moved || x_ref_.size() != P.size()) rebuild(P);
  }
  /// Particle i has moved more than half the skin since the last rebuild.
  bool movedFar(const Particles& P, size_t i) const {
    return x_ref_.size() != P.size() || (P.x[i] - x_ref_[i]).squaredNorm() > moved_lim2_[i];
  }
  /// The list was built for n particles (it may still need a rebuild: movedFar).
  bool listBuilt(size_t n) const { return x_ref_.size() == n; }
  /// How far x is from particle i's position at the last rebuild [m] (listBuilt first).
  double distanceFromReference(size_t i, const Vec3& x) const { return (x - x_ref_[i]).norm(); }
  /// Half the skin of particle i [m]: the list holds while no particle has moved farther than
  /// its own (kSkin of its h: with variable h a pair's skin is kSkin h_ab, the sum of halves).
  double halfSkin(size_t i) const { return 0.5 * kSkin * hmove_[i]; }
  /// Particle i's smoothing length as the solver uses it.
  double smoothingLength(const Particles& P, size_t i) const {
    return cfg_.variable_h && P.h[i] > 0.0 ? P.h[i] : cfg_.h;
  }
  /// f(j) for every neighbour-list candidate j of particle i (real indices; a ghost stands for
  /// its source), as of the last evaluation.
  template <class F>
  void forEachNeighbour(size_t i, F&& f) const {
    const uint32_t r = row_of_[i];
    const size_t n = row_of_.size();
    for (uint32_t q = list_start_[r]; q < list_start_[r + 1]; ++q) {
      const uint32_t s = packed_src_[list_[q]];
      f(s < n ? size_t(s) : size_t(ghosts_[s - n].src));
    }
  }
  /// Pressure, sound speeds and shear modulus of every particle.
  void computeEos(const Particles& P, EosState& eos) const;
  /// SPH mass of particle i for the pair sums (rz: per radian of the ring, divided by r).
  double sphMass(const Particles& P, size_t i) const;

  const SolverConfig& config() const { return cfg_; }
  const std::vector<Material>& materials() const { return materials_; }
  const GaussianKernel& kernel() const { return kernel_; }
  /// Neighbour counts of the last evaluation (real particles, excluding self).
  const std::vector<int>& neighbourCounts() const { return neighbours_; }
  size_t ghostCount() const { return ghosts_.size(); }
  /// Force a neighbour-list rebuild at the next evaluation (checkpoint boundaries: see
  /// RunSpec::checkpoint_steps).
  void invalidate() { x_ref_.clear(); }
  /// Neighbour-list rebuilds so far.
  long rebuilds() const { return rebuilds_; }
  /// Extra search radius of the neighbour list, in units of h: the list is rebuilt once any
  /// particle has moved more than half of it.
  static constexpr double kSkin = 0.3;

 private:
  SolverConfig cfg_;
  std::vector<Material> materials_;
  GaussianKernel kernel_;
  /// A ghost: the image of a real particle through mirror planes and periodic shifts.
  struct Ghost {
    uint32_t src;
    bool flip_x, flip_y, flip_z;
    double shift_x, shift_y, shift_z;
  };
  CellGrid grid_;
  EosState eos_;
  std::vector<NeighbourData> data_, packed_;
  std::vector<Ghost> ghosts_;
  std::vector<uint32_t> packed_src_;   ///< packed (sorted) slot -> real index or n + ghost index
  std::vector<uint32_t> real_slots_;   ///< packed slots of the real particles, in sorted order
  std::vector<uint32_t> list_start_, list_;  ///< per real slot (sorted order): candidate slots
  std::vector<uint32_t> row_of_;       ///< real index -> its row of list_start_
  std::vector<uint32_t> ghost_start_, ghost_slots_;  ///< per real index: the packed slots of its ghosts
  std::vector<Vec3> x_ref_;            ///< positions at the last rebuild
  std::vector<double> hmove_;          ///< per particle: the h its half skin is measured in
  std::vector<double> moved_lim2_;     ///< per particle: (its half skin)^2
  double h_max_ = 0.0;                 ///< the largest smoothing length at the last rebuild
  std::vector<int> neighbours_;
  long rebuilds_ = 0;
  bool needsRebuild(const Particles& P) const;
  void rebuild(const Particles& P);
  /// ghosts_ for the particles within `reach` of a boundary; returns the real positions followed
  /// by the ghosts' (rebuild).
  std::vector<Vec3> makeGhosts(const Particles& P, double reach);
  /// Variable h: the points (real and ghost) in classes of h a factor 2 wide, each class in a
  /// grid of its own cells, so that a fine particle searches the coarse ones as wide as they
  /// need and its fine neighbours no wider than a uniform lattice's (rebuild).
  struct HClass {
    std::vector<uint32_t> members;  ///< point indices (real, then ghosts: n + k), ascending
    double h_max = 0.0;
    CellGrid grid;                  ///< over the members' positions
  };
  std::vector<HClass> h_classes_;
  std::vector<double> h_point_;     ///< per point (real, then ghosts): its h
  void buildHClasses(const std::vector<Vec3>& pos, bool flat_y);
  /// Variable h: particle ki's (sorted slot) candidates, in ascending slot order (rebuild).
  void addVariableCandidates(uint32_t ki, const std::vector<Vec3>& pos, const std::vector<uint32_t>& slot_of,
                             std::vector<uint32_t>& L) const;
  /// ghost_start_, ghost_slots_ from the packed slots of the ghosts (rebuild).
  void indexGhostSlots(size_t n);
  NeighbourData ghostData(const Ghost& g) const;
  /// Particle i's equation of state (eos_) and what it contributes to its neighbours' sums
  /// (data_).
  void eosAt(const Particles& P, size_t i, EosState& eos, const std::vector<double>* pressure = nullptr) const;
  void packParticle(const Particles& P, size_t i);
  /// The packed copy (packed_) of every particle's state, or only of the `needed` ones and their
  /// ghosts (the rest of packed_ is left as it was: no active particle's sum reads it).
  void packAll(const Particles& P, Rates& out, const std::vector<double>* pressure = nullptr);
  /// The per-particle buffers (and `out`) sized for n particles and the list's packed slots.
  void sizeBuffers(size_t n, Rates& out);
  void packSome(const Particles& P, Rates& out, const std::vector<uint32_t>& needed,
                const std::vector<double>* pressure);
  /// The gather loop over the neighbours of every real particle, or of the listed ones (RZ: the
  /// geometry).
  template <bool RZ, bool VarH, bool Tensionless>
  void pairLoop(const Particles& P, Rates& out, const std::vector<uint32_t>* active);
  /// pairLoop for this geometry and smoothing-length policy.
  void runPairLoop(const Particles& P, Rates& out, const std::vector<uint32_t>* active);
  /// A particle's rates from its neighbour sums; returns its stable step.
  template <bool RZ>
  double finishParticle(const Particles& P, size_t i, const NeighbourData& a, const PairSums& s,
                        Rates& out) const;
  /// d visc_factor / dt of particle i (the switch; 0 with the published scheme).
  /// gradv: the plain velocity gradient d_b v^a (with the hoop rate), for the Balsara factor.
  double viscosityFactorRate(const Particles& P, size_t i, const Mat3& gradv) const;
  /// The correction matrix M (its 6 sums) well conditioned: det M above 0.1 of its mean diagonal
  /// cubed (in rz with the theta row set to 1), for the corrected continuity (docs/model.md 1e).
  bool wellConditioned(const double M[6]) const;
  /// The kernel-correction matrix sum_j V_j grad W (x) (x_j - x_i) from its 6 sums (xx yy zz xy
  /// xz yz); rz: its theta row 1.
  Mat3 momentMatrix(const double M[6]) const;
  Mat3 strainRateGradient(const Particles& P, size_t i, const Mat3& Ap, const double M[6], double hoop) const;
  /// The Courant, viscous and force limits of particle i's step; step_h > 0 replaces its h.
  double stableStep(const Particles& P, size_t i, double div, double mu_max, double cs_max, const Vec3& acc,
                    double step_h) const;
  /// The step length of fixed particle a: the smallest h_ab of its pairs with moving
  /// neighbours (0: it has none).
  double wallStepH(const Particles& P, const NeighbourData& a, const NeighbourSet& nb) const;
  /// The list's search radius for particle i: kernel cut-off plus skin at h_ab with the
  /// largest h (every pair's reach, (support + skin) h_ab, is within it).
  double searchReach(double h_i) const;
};

}  // namespace crater
