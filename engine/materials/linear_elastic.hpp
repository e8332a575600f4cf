#pragma once
/// @file linear_elastic.hpp
/// @brief Linear-elastic pressure p = K (rho/rho_ref - 1) for the projectile, docs/model.md section 4.
#include <cmath>

namespace crater {

struct LinearElastic {
  double rho_ref;  ///< reference density [kg/m^3]
  double K;        ///< bulk modulus [Pa]
  double G;        ///< shear modulus [Pa]

  /// Pressure [Pa]; tension allowed.
  double pressure(double rho) const { return K * (rho / rho_ref - 1.0); }
  double density(double P) const { return rho_ref * (1.0 + P / K); }
  double bulk_sound_speed() const { return std::sqrt(K / rho_ref); }
  /// Elastic P-wave speed, the fastest signal in the solid [m/s].
  double vp() const { return std::sqrt((K + 4.0 / 3.0 * G) / rho_ref); }
  double vs() const { return std::sqrt(G / rho_ref); }
};

}  // namespace crater
