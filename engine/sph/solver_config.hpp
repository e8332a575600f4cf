#pragma once
/// @file solver_config.hpp
/// @brief Numerical settings shared by the rate evaluation and the integrator.
#include <vector>

#include "sph/geometry.hpp"

namespace crater {

/// A boundary handled by ghost copies of the particles near it.
struct GhostRule {
  /// Mirror: a plane at lo bounding the domain from below (x >= lo); MirrorUpper: a plane at hi
  /// bounding it from above (x <= hi), e.g. a slip wall; Periodic: the interval [lo, hi).
  enum Kind { Mirror, Periodic, MirrorUpper } kind = Mirror;
  int axis = 0;            ///< 0: x, 1: y, 2: z (a slip floor; mirrors only)
  double lo = 0.0, hi = 0.0;
};

struct SolverConfig {
  Geometry geometry = Geometry::ThreeD;
  double h = 0.005;                 ///< the smoothing length (a graded target's finest)
  /// Each particle's own h (Particles::h, a graded target), pairs at h_ab = (h_a + h_b) / 2
  /// (docs/model.md 1c). false: h everywhere (the code path is the uniform one, bit for bit).
  bool variable_h = false;
  double support = 2.0;
  double gravity = 9.8;
  double alpha = 1.0, beta = 2.0;   ///< Monaghan viscosity (the coefficients' maxima with the switch)
  /// The Morris & Monaghan (1997) switch (docs/model.md 1b): each particle's coefficients are
  /// alpha_i = f_i alpha, beta_i = f_i beta, with Particles::visc_factor f_i evolving as
  /// df/dt = max(-div v, 0) (1 - f) - (f - f_min) decay c / h. false: the published scheme.
  bool viscosity_switch = false;
  /// The switch's source times the Balsara (1995) factor xi = |div v| / (|div v| + |curl v| +
  /// 1e-4 c / h) (docs/model.md 1b): compression in a shear flow raises it less.
  bool balsara_limiter = false;
  /// A pair of two bodies (projectile and sand) whose summed stress pulls them together along
  /// the pair line exerts no stress force (docs/model.md 1d); false: every pair alike (the paper's).
  bool tensionless_contact = false;
  /// The density rate from the neighbours' masses, -sum_j m_j (v_j - v_i) . grad W (docs/model.md
  /// 1e), instead of the paper's volumes times rho_i; false: the paper's.
  bool mass_continuity = false;
  /// The density rate from the kernel-corrected velocity gradient of the stress rate, -rho_i
  /// tr(grad v) (docs/model.md 1e), where that correction is on; false: the plain gradient.
  bool corrected_continuity = false;
  /// A granular particle dilates no further than density_floor rho_0 (docs/model.md 1e); 0: no
  /// floor (the paper's).
  double density_floor = 0.0;
  double visc_factor_min = 0.1;     ///< f_min = alpha_min / alpha
  double switch_decay = 0.2;        ///< the decay constant (l of tau = h / (l c))
  double cfl = 0.5;
  bool kernel_correction = true;    ///< corrected gradient L grad W in the stress rate (docs/model.md 1)
  bool correct_projectile = true;   ///< ... in the projectile's too (Scene::correct_projectile)
  double c_floor = 0.0;             ///< sound-speed floor for the time step (docs/model.md 3)
  double damping_rate = 0.0;        ///< velocity damping [1/s], only while settling
  /// The step's signal speed includes the neighbours' (individual time steps).
  bool neighbour_signal = false;
  std::vector<GhostRule> ghosts;

  int dim() const { return geometry == Geometry::RZ ? 2 : 3; }
  /// 1/r is regularised below this radius in the r-z hoop terms.
  double axisRadius() const { return 0.25 * h; }
};

}  // namespace crater
