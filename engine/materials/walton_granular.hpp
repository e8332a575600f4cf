#pragma once
/// @file walton_granular.hpp
/// @brief Hertzian (Walton) granular equation of state for dry sand, docs/model.md section 3.
#include <cmath>

namespace crater {

/// Immutable parameters of the Walton granular law for one target (grain material plus the
/// target's initial porosity and chosen Poisson ratio). All SI.
struct WaltonGranular {
  double rho_s;     ///< grain density [kg/m^3]
  double G_s;       ///< grain shear modulus [Pa]
  double nu_s;      ///< grain Poisson ratio [-]
  double n;         ///< contacts per sphere (coordination number) [-]
  double phi0;      ///< initial (reference) porosity [-]
  double nu_t;      ///< target (bulk) Poisson ratio, sets s_t [-]

  double rho0() const { return (1.0 - phi0) * rho_s; }

  /// Shear-stiffness parameter s_t from the target Poisson ratio (docs/model.md 3).
  double s_t() const {
    return 0.5 * ((2.0 - nu_s) / (1.0 - nu_s)) * ((1.0 - 4.0 * nu_t) / (1.0 + nu_t));
  }
  /// G_eff / K_eff (pressure independent): (3/5)[1 + 3(1-nu_s)/(2-nu_s) s_t].
  double shear_to_bulk() const { return 0.6 * (1.0 + 3.0 * (1.0 - nu_s) / (2.0 - nu_s) * s_t()); }

  /// Prefactor of P(rho): n G_s rho_0 / (3 sqrt(2) pi (1-nu_s) rho_s).
  double p_scale() const {
    return n * G_s * rho0() / (3.0 * std::sqrt(2.0) * M_PI * (1.0 - nu_s) * rho_s);
  }

  /// @brief Pressure of the granular law, P(rho) [Pa]; zero for rho <= rho_0 (no tension).
  /// (rho/rho_0)^(2/3) - 1 is formed as expm1((2/3) log1p(delta)): near rho_0 (the free surface)
  /// the plain difference would lose most of its digits.
  double pressure(double rho) const {
    const double delta = (rho - rho0()) / rho0();
    if (delta <= 0.0) return 0.0;
    const double a = std::expm1(std::log1p(delta) * (2.0 / 3.0));
    return p_scale() * a * std::sqrt(a);
  }
  /// @brief Inverse law: the density at pressure P >= 0 [kg/m^3].
  double density(double P) const {
    if (P <= 0.0) return rho0();
    const double a = std::cbrt((P / p_scale()) * (P / p_scale()));   // (P/C)^(2/3)
    return rho0() * std::exp(1.5 * std::log1p(a));
  }
  /// @brief Effective bulk modulus K_eff(P) [Pa]; the porosity follows the current density,
  /// phi = 1 - rho/rho_s, so that rho dP/drho = K_eff(P(rho)) holds exactly.
  double bulk_modulus(double P, double rho) const {
    if (P <= 0.0) return 0.0;
    const double solid = rho / rho_s;   // 1 - phi
    const double num = n * n * solid * solid * G_s * G_s * P;
    const double den = 18.0 * M_PI * M_PI * (1.0 - nu_s) * (1.0 - nu_s);
    return std::cbrt(num / den);
  }
  double shear_modulus(double P, double rho) const { return shear_to_bulk() * bulk_modulus(P, rho); }
  /// Bulk sound speed sqrt(K_eff/rho) [m/s] (artificial viscosity and time step).
  double bulk_sound_speed(double P, double rho) const { return std::sqrt(bulk_modulus(P, rho) / rho); }
  /// P-wave speed V_p = sqrt((K + 4/3 G)/rho) [m/s].
  double vp(double P) const {
    const double rho = density(P);
    const double K = bulk_modulus(P, rho);
    return std::sqrt((K + 4.0 / 3.0 * shear_to_bulk() * K) / rho);
  }
  /// S-wave speed V_s = sqrt(G/rho) [m/s].
  double vs(double P) const {
    const double rho = density(P);
    return std::sqrt(shear_modulus(P, rho) / rho);
  }
};

}  // namespace crater
