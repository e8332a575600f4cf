#pragma once
/// @file particles.hpp
/// @brief Particle state, structure of arrays with one field registry. Positions are 3-vectors
/// in both geometries; in the r-z geometry x is the radius r, y is always 0 and the yy slot of
/// tensors is the hoop (theta-theta) component, so one set of arrays and loops serves both.
#include <array>
#include <cstdint>
#include <tuple>
#include <vector>
#include <Eigen/Core>

namespace crater {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

enum Body : uint8_t { kTarget = 0, kProjectile = 1 };

struct Particles {
  std::vector<Vec3> x, v;
  std::vector<double> rho, u;
  /// The parts of u done by the artificial viscosity and by the deviatoric stress (the Pi and S
  /// terms of du/dt, docs/model.md 1), integrated beside u [J/kg]. Diagnostics
  /// only: they do not feed back. What is left of u is the pressure work.
  std::vector<double> u_viscous, u_deviatoric;
  /// The artificial viscosity's coefficient as a fraction of its maximum, alpha_i / alpha
  /// (docs/model.md 1b): 1 throughout with the published scheme; evolved by the Morris &
  /// Monaghan (1997) switch otherwise.
  std::vector<double> visc_factor;
  std::vector<Mat3> S;           ///< deviatoric stress (symmetric, trace-free)
  /// Smoothing length [m]: the lattice spacing the particle was cut from (a graded target's
  /// grows away from the impact, docs/model.md 1c), fixed for the run. Read by the solver only
  /// with SolverConfig::variable_h; a uniform run uses SolverConfig::h everywhere.
  std::vector<double> h;
  std::vector<double> mass;      ///< physical mass: the particle (3d) or the whole ring (rz) [kg]
  std::vector<uint8_t> material; ///< index into the run's material table
  std::vector<uint8_t> fixed;    ///< 1: container wall, held in place
  std::vector<uint8_t> body;     ///< Body
  std::vector<uint32_t> id;      ///< stable identity

  /// The field registry: every per-particle array, in one order (the checkpoint's), with its
  /// name and the name it has in VTK snapshots (nullptr: not written as such).
  static constexpr std::array<const char*, 14> kFieldNames = {
      "x", "v", "rho", "u", "u_viscous", "u_deviatoric", "visc_factor", "S", "h", "mass", "material", "fixed", "body", "id"};
  static constexpr std::array<const char*, 14> kVtkNames = {
      nullptr, "velocity", "density", "internal_energy", "viscous_heat", "deviatoric_work", "viscosity_factor",
      nullptr, "smoothing_length", "mass", nullptr, "fixed", "body", nullptr};
  auto fields() {
    return std::tie(x, v, rho, u, u_viscous, u_deviatoric, visc_factor, S, h, mass, material, fixed, body, id);
  }
  auto fields() const {
    return std::tie(x, v, rho, u, u_viscous, u_deviatoric, visc_factor, S, h, mass, material, fixed, body, id);
  }
  /// f(index, array) for every field, in registry order.
  template <class F>
  void forEachField(F&& f) { visit(fields(), f, std::make_index_sequence<kFieldNames.size()>{}); }
  template <class F>
  void forEachField(F&& f) const { visit(fields(), f, std::make_index_sequence<kFieldNames.size()>{}); }

  /// The scalar fields a time step advances with a rate (Rates::scalarRates, same order).
  auto evolvedScalars() { return std::tie(rho, u, u_viscous, u_deviatoric, visc_factor); }
  auto evolvedScalars() const { return std::tie(rho, u, u_viscous, u_deviatoric, visc_factor); }

  size_t size() const { return x.size(); }
  /// Adds a particle; `smoothing` is its h (0: the run's uniform h, set by the caller's config).
  void add(const Vec3& pos, const Vec3& vel, double density, double m, uint8_t mat, bool is_fixed, Body b,
           double smoothing = 0.0) {
    const size_t i = size();
    forEachField([](size_t, auto& a) { a.emplace_back(); });
    x[i] = pos;
    v[i] = vel;
    rho[i] = density;
    u[i] = u_viscous[i] = u_deviatoric[i] = 0.0;
    visc_factor[i] = 1.0;
    S[i].setZero();
    h[i] = smoothing;
    mass[i] = m;
    material[i] = mat;
    fixed[i] = is_fixed ? 1 : 0;
    body[i] = b;
    id[i] = uint32_t(i);
  }

 private:
  template <class T, class F, size_t... I>
  static void visit(T&& t, F& f, std::index_sequence<I...>) { (f(I, std::get<I>(t)), ...); }
};
static_assert(std::tuple_size_v<decltype(std::declval<Particles&>().fields())> == Particles::kFieldNames.size(),
              "every field of Particles is in its registry");

/// Time derivatives of the evolved fields, one entry per particle.
struct Rates {
  std::vector<Vec3> dv;
  std::vector<double> drho, du;
  std::vector<double> du_viscous, du_deviatoric;  ///< the Pi and S parts of du (Particles::u_viscous)
  std::vector<double> dvisc_factor;               ///< Particles::visc_factor (0 with the published scheme)
  std::vector<Mat3> dS;
  std::vector<double> dt;      ///< each particle's stable step
  double dt_limit = 0.0;       ///< stable step from this evaluation (min over the evaluated particles)
  /// The rates of Particles::evolvedScalars, in its order.
  auto scalarRates() const { return std::tie(drho, du, du_viscous, du_deviatoric, dvisc_factor); }
  void resize(size_t n) {
    dv.resize(n); drho.resize(n); du.resize(n); du_viscous.resize(n); du_deviatoric.resize(n); dS.resize(n);
    dvisc_factor.resize(n);
    dt.resize(n);
  }
  /// Particle i's rates (not its stable step) taken from `from`.
  void copyParticle(const Rates& from, size_t i) {
    dv[i] = from.dv[i]; drho[i] = from.drho[i]; du[i] = from.du[i];
    du_viscous[i] = from.du_viscous[i]; du_deviatoric[i] = from.du_deviatoric[i]; dS[i] = from.dS[i];
    dvisc_factor[i] = from.dvisc_factor[i];
  }
};

}  // namespace crater
