#pragma once
#include <cmath>
/// @file scene.hpp
/// @brief A scene (one impact simulation) parsed once into typed, validated structs.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "materials/material_library.hpp"
#include "sph/geometry.hpp"

namespace crater {

enum class TargetShape { Hemisphere, Box, Cylinder };
/// Shell: fixed particles on every side; Floor: fixed particles below only (a rough base);
/// SlipFloor: no fixed particles, a frictionless mirror plane below (docs/model.md 5).
enum class WallKind { Shell, Floor, SlipFloor };

struct TargetSpec {
  TargetShape shape = TargetShape::Hemisphere;
  bool radius_auto = false;   ///< "radius": "auto": sized by crater planning (pi-scaling)
  bool depth_given = false;   ///< a cylinder's depth was given (else it follows the radius)
  double radius = 0.15;       ///< hemisphere / cylinder radius [m]
  double depth = 0.0;         ///< cylinder / box depth [m] (0: equal to radius)
  double size_x = 0.0, size_y = 0.0;  ///< box full widths [m]
  double shell = 0.005;       ///< fixed container wall thickness [m]
  WallKind walls = WallKind::Shell;
  /// A cylinder on a floor ("walls": "floor"): the floor's radius [m], 0 when it ends at the
  /// cylinder's edge. A wider floor carries the heap of a column released on it (the column
  /// collapse, docs/validation.md), which would otherwise fall off the floor's edge.
  double floor_radius = 0.0;
  bool periodic = false;      ///< box only: periodic in x and y
  std::string material = "quartz";
  double porosity = 0.4;
  double poisson = 0.25;
};

struct ProjectileSpec {
  bool present = true;
  std::string shape = "cylinder";  ///< cylinder | sphere
  double radius = 0.005;
  double height = 0.01;
  std::string material = "polycarbonate";
  double speed = 100.0;
  double angle_deg = 90.0;         ///< from the horizontal; 90 = vertical, downrange +x
  /// Nominal volume of the body (cylinder or sphere): with the material density, the m_p of
  /// the pi groups (docs/model.md 7).
  double volume() const;
};

struct RunSpec {
  double end_time = 0.3;
  double settle_time = -1.0;   ///< < 0: automatic (see settle.cpp)
  double cfl = 0.5;
  double energy_interval = 0.0; ///< 0: automatic (end_time / 500)
  int snapshots = 0;            ///< VTU snapshots over the run (0: none)
  /// Stop once the crater has stopped growing (Simulation::autoEndCheck), end_time a ceiling.
  bool auto_end = false;
  /// Run a target smaller than 1.5 x the predicted crater radius (docs/model.md 8), accepting a
  /// crater shrunk by the wall (short runs, target-size studies); refused otherwise.
  bool allow_small_target = false;
  /// Every this many steps the neighbour list is rebuilt and (in `crater run`) a checkpoint is
  /// written. The rebuild happens whether or not a checkpoint is written, so a run resumed from
  /// a checkpoint is bit-identical to an uninterrupted one (0: never).
  int checkpoint_steps = 1000;
  /// The most particles the run may have (0: what half of this machine's memory holds;
  /// particle_count.hpp). Like allow_small_target, a permission: not part of a point's id.
  long max_particles = 0;
};

/// Seismic probes (docs/model.md 6): every depth x every distance from the impact point, on the +x axis.
struct DiagnosticsSpec {
  std::vector<double> probe_depths = {0.005, 0.025};
  std::vector<double> probe_distances = {0.05, 0.07, 0.09};
  double probe_interval = 0.0;  ///< sampling interval [s] (0: min(end_time / 2000, h / (2 V_p(P_0))))
  /// The -3 dB bandwidth [Hz] of the accelerometer whose record the filtered peaks stand for
  /// (measure/low_pass.hpp): 10 kHz, the usable range of a small piezoelectric accelerometer.
  double accelerometer_bandwidth = 1e4;
};

struct Scene {
  Geometry geometry = Geometry::ThreeD;
  /// "geometry": "auto": resolveScene chooses the cheapest model that gives this scene's result
  /// (rz, or the 3d quarter or half through mirror planes) and says why in geometry_reason.
  bool geometry_auto = false;
  std::string geometry_reason;
  bool symmetry_x = false;  ///< mirror plane x = 0 (3d only)
  bool symmetry_y = false;  ///< mirror plane y = 0 (3d only)
  TargetSpec target;
  ProjectileSpec projectile;
  double h = 0.00258;
  double support = 2.0;     ///< kernel cut-off in units of h
  /// resolution.jitter: each moving target particle starts displaced from its lattice point by
  /// up to this fraction of h along each axis (uniform, before the settling), so that replicates
  /// with other resolution.seed values differ in every particle's packing, not only in one
  /// body's round-off (docs/validation.md, replicates). 0, the published lattice, by default.
  double jitter = 0.0;
  long seed = 0;            ///< resolution.seed: which jitter (a replicate's member number)
  /// A graded target (docs/model.md 1c; a hemisphere, rz or 3d): the lattice spacing is h within
  /// graded_radius of the impact point, then grows by `grading_ratio` per hemispherical shell up
  /// to h_far. Each particle carries its spacing as its smoothing length. graded_radius 0: the
  /// uniform lattice.
  double graded_radius = 0.0;
  double h_far = 0.0;
  double grading_ratio = 1.1;
  bool graded() const { return graded_radius > 0.0; }
  /// The contact zone of a graded rz target (docs/model.md 1c): the square lattice of spacing
  /// contact_h (< h) within contact_radius of the impact point, then shells whose spacing grows
  /// by grading_ratio to h, then the lattice of h. The projectile's first contact, which sets
  /// how deep it goes and so the crater's floor, is resolved there (docs/convergence.md).
  /// contact_h 0: none.
  double contact_h = 0.0;
  double contact_radius = 0.0;
  bool contactZone() const { return contact_h > 0.0; }
  /// The sand's spacing at the impact point: contact_h in a contact zone, else h.
  double impactSpacing() const { return contactZone() ? contact_h : h; }
  /// resolution.projectile_h: the projectile's lattice spacing and smoothing length, from half
  /// the sand's spacing at the impact point (impactSpacing) to it (docs/model.md 1c): its rings
  /// finer than the sand's, to measure what the projectile's resolution does to the crater
  /// (docs/convergence.md). 0: impactSpacing().
  double projectile_h = 0.0;
  double projectileSpacing() const { return projectile_h > 0.0 ? projectile_h : impactSpacing(); }
  /// resolution.projectile_h = "fitted": the largest spacing up to h that puts a whole number of
  /// rings across r_p, r_p / ceil(r_p / h) (h itself where r_p is a multiple of h).
  static double fittedProjectileSpacing(double r_p, double h) {
    const double f = r_p / std::ceil(r_p / h - 1e-9);
    return std::abs(f - h) <= 1e-9 * h ? h : f;
  }
  /// Particles of more than one smoothing length: the solver's variable-h path.
  bool variableH() const { return graded() || projectileSpacing() != h; }  // a contact zone is graded
  double gravity = 9.8;
  double alpha = 1.0, beta = 2.0;
  /// viscosity.scheme: "published" (alpha and beta everywhere, the paper's) or
  /// "morris_monaghan" (the switch of docs/model.md 1b: alpha and beta are the maxima, each
  /// particle's share falls to alpha_min / alpha away from compression at the rate `decay`).
  bool viscosity_switch = false;
  /// "morris_monaghan_balsara": the same switch whose compression source is limited by the
  /// Balsara (1995) factor |div v| / (|div v| + |curl v| + 1e-4 c / h), so that shear does not
  /// raise it (docs/model.md 1b).
  bool balsara_limiter = false;
  double alpha_min = 0.1, switch_decay = 0.2;
  bool kernel_correction = true;
  /// numerics.kernel_correction = "target": the corrected gradient in the sand's stress rate
  /// only; the projectile's uses the plain one (both allowed by docs/model.md 1). The default for an
  /// oblique impact (true for a vertical one): a sheared projectile a few particles across gains
  /// energy from the mismatch between a corrected strain rate and the plain-gradient work
  /// (docs/validation.md, oblique impact).
  bool correct_projectile = true;
  bool correct_projectile_given = false;  ///< numerics.kernel_correction was given
  /// numerics.time_steps: "individual" (the default: each particle its own power-of-two step,
  /// sph/block_integrator.hpp) or "global" (one step for all, the smallest stable one).
  bool individual_steps = true;
  /// numerics.contact: "bonded" (the paper's: a pair across the projectile's face like any
  /// other) or "tensionless" (such a pair exerts no stress force while it pulls, docs/model.md 1d).
  bool tensionless_contact = false;
  /// numerics.continuity: "published" (d rho_i/dt = -rho_i sum_j (m_j/rho_j) (v_j - v_i) . grad W)
  /// or "mass" (-sum_j m_j (v_j - v_i) . grad W, the rate of the summation density: docs/model.md 1e)
  /// or "corrected" (-rho_i tr(L-corrected grad v), the stress rate's gradient: docs/model.md 1e).
  bool mass_continuity = false;
  bool corrected_continuity = false;
  /// numerics.density_floor: the fraction of rho_0 below which a granular particle dilates no
  /// further (docs/model.md 1e; 0: none, the paper's continuity as written). Its default,
  /// defaultDensityFloor(), is 0.5 with the corrected continuity and with a contact zone.
  double density_floor = 0.0;
  static constexpr double kDensityFloor = 0.5;  ///< its sensitivity: docs/convergence.md
  double defaultDensityFloor() const { return corrected_continuity || contactZone() ? kDensityFloor : 0.0; }
  RunSpec run;
  DiagnosticsSpec diagnostics;
  MaterialLibrary library = MaterialLibrary::builtin();
  nlohmann::json source;    ///< the scene as given (after overrides)

  Material targetMaterial() const;
  Material projectileMaterial() const;
  /// Fraction of the body the particles stand for: 1 in rz and full 3d, 1/2 and 1/4 with one
  /// and two symmetry planes.
  double modelledFraction() const;
  /// The full scene with every default filled in, for result files and point hashing.
  nlohmann::json resolved() const;
};

// A scene goes from JSON to a run in three steps; each throws SceneError naming the field.
/// 1. Read: every field typed and range-checked, defaults filled in, unknown keys refused.
Scene readScene(const nlohmann::json& j);
/// 2. Resolve: the values that depend on other fields ("radius": "auto" from the predicted
/// crater, the oblique projectile's kernel correction).
void resolveScene(Scene& s);
/// 3. Check the fields against each other: materials of the right kind, h against the target
/// and the projectile, the target against the predicted crater (docs/model.md 8) unless allowed.
void checkScene(const Scene& s);
/// The target-size problem of a resolved scene that `crater run` refuses ("" when none), with
/// or without run.allow_small_target.
std::string smallTargetProblem(const Scene& s);

/// Read, resolve and check.
Scene parseScene(const nlohmann::json& j);
/// A scene file with --set overrides applied, as JSON.
nlohmann::json sceneJson(const std::string& file, const std::vector<std::string>& overrides = {});
/// Read a scene file, apply --set overrides, parse.
Scene loadScene(const std::string& file, const std::vector<std::string>& overrides = {});

}  // namespace crater
