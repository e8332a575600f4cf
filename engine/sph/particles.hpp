#pragma once
/// @file particles.hpp
/// @brief Particle state, structure of arrays. Positions are 3-vectors in both geometries; in
/// the r-z geometry x is the radius r, y is always 0 and the yy slot of tensors is the hoop
/// (theta-theta) component, so one set of arrays and loops serves both.
#include <cstdint>
#include <vector>
#include <Eigen/Core>

namespace crater {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

enum Body : uint8_t { kTarget = 0, kProjectile = 1 };

struct Particles {
  std::vector<Vec3> x, v;
  std::vector<double> rho, u;
  /// The parts of u done by the artificial viscosity and by the deviatoric stress (MODEL.md 1's
  /// Pi and S terms of du/dt), integrated beside u [J/kg]. Diagnostics only: they do not feed
  /// back. What is left of u is the pressure work.
  std::vector<double> u_viscous, u_deviatoric;
  std::vector<Mat3> S;           ///< deviatoric stress (symmetric, trace-free)
  std::vector<double> mass;      ///< physical mass: the particle (3d) or the whole ring (rz) [kg]
  std::vector<uint8_t> material; ///< index into the run's material table
  std::vector<uint8_t> fixed;    ///< 1: container wall, held in place
  std::vector<uint8_t> body;     ///< Body
  std::vector<uint32_t> id;      ///< stable identity

  size_t size() const { return x.size(); }
  void add(const Vec3& pos, const Vec3& vel, double density, double m, uint8_t mat, bool is_fixed, Body b) {
    x.push_back(pos);
    v.push_back(vel);
    rho.push_back(density);
    u.push_back(0.0);
    u_viscous.push_back(0.0);
    u_deviatoric.push_back(0.0);
    S.push_back(Mat3::Zero());
    mass.push_back(m);
    material.push_back(mat);
    fixed.push_back(is_fixed ? 1 : 0);
    body.push_back(b);
    id.push_back(uint32_t(id.size()));
  }
};

/// Time derivatives of the evolved fields, one entry per particle.
struct Rates {
  std::vector<Vec3> dv;
  std::vector<double> drho, du;
  std::vector<double> du_viscous, du_deviatoric;  ///< the Pi and S parts of du (Particles::u_viscous)
  std::vector<Mat3> dS;
  double dt_limit = 0.0;       ///< stable step from this evaluation (min over particles)
  void resize(size_t n) {
    dv.resize(n); drho.resize(n); du.resize(n); du_viscous.resize(n); du_deviatoric.resize(n); dS.resize(n);
  }
};

}  // namespace crater
