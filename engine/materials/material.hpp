#pragma once
/// @file material.hpp
/// @brief A resolved material of a run: its equation of state and its yield law.
#include <string>

#include "materials/linear_elastic.hpp"
#include "materials/walton_granular.hpp"
#include "materials/yield.hpp"

namespace crater {

enum class MaterialKind { Granular, Elastic };

/// One material as the solver sees it: immutable, no particle state.
struct Material {
  std::string name;
  MaterialKind kind = MaterialKind::Granular;
  WaltonGranular granular{};   ///< valid when kind == Granular (Drucker-Prager yield)
  LinearElastic elastic{};     ///< valid when kind == Elastic (von Mises yield)
  DruckerPrager dp{0.0};
  VonMises vm{0.0};
  double grain_bulk_modulus = 0.0;  ///< informational (granular)
  /// Gravity-regime pi-scaling of the crater radius, pi_R = C0 pi_2^a pi_4^b (docs/model.md 7), used
  /// only to plan a scene (predicted crater, target size), never by the solver.
  struct CraterScaling {
    bool known = false;
    double a = 0.0, C0 = 0.0;
    std::string source;
  } crater_scaling;

  double referenceDensity() const { return kind == MaterialKind::Granular ? granular.rho0() : elastic.rho_ref; }
  double pressure(double rho) const {
    return kind == MaterialKind::Granular ? granular.pressure(rho) : elastic.pressure(rho);
  }
  double densityAt(double P) const {
    return kind == MaterialKind::Granular ? granular.density(P) : elastic.density(P);
  }
  double yieldStrength(double p) const { return kind == MaterialKind::Granular ? dp.strength(p) : vm.strength(p); }
};

}  // namespace crater
