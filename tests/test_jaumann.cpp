// Unit: a rigidly rotating stressed body keeps its stress invariants (Jaumann rate, docs/model.md 1).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "test_support.hpp"

using namespace crater;

TEST(Jaumann, RigidRotationKeepsStressInvariants) {
  const double h = 0.002, omega = 50.0;  // rad/s about z
  Particles P;
  testutil::addBlock(P, 6, 6, 6, h, Vec3(-3 * h, -3 * h, -3 * h), 1200.0, Vec3::Zero(), 0, kProjectile);
  Eigen::Matrix3d S0;
  S0 << 2.0, 0.5, -0.3, 0.5, -1.0, 0.2, -0.3, 0.2, -1.0;
  S0 *= 1e6;
  for (auto& S : P.S) S = S0;
  const Vec3 w(0, 0, omega);
  auto setRigid = [&](double t) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(omega * t, Vec3::UnitZ()).toRotationMatrix();
    for (size_t i = 0; i < P.size(); ++i) P.v[i] = w.cross(P.x[i]);
    return R;
  };
  RateEvaluator ev(testutil::plainConfig(h), {testutil::polycarbonate()});
  // Integrate dS/dt from the engine's rates (midpoint), with positions moved rigidly.
  const double T = (M_PI / 2) / omega;
  const int n = 400;
  const double dt = T / n;
  std::vector<Vec3> x0 = P.x;
  Rates r;
  for (int s = 0; s < n; ++s) {
    const double t = s * dt;
    auto place = [&](double tt) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(omega * tt, Vec3::UnitZ()).toRotationMatrix();
      for (size_t i = 0; i < P.size(); ++i) P.x[i] = R * x0[i];
      setRigid(tt);
    };
    std::vector<Mat3> Sn = P.S;
    place(t);
    ev.evaluate(P, r);
    for (size_t i = 0; i < P.size(); ++i) P.S[i] = Sn[i] + 0.5 * dt * r.dS[i];
    place(t + 0.5 * dt);
    ev.evaluate(P, r);
    for (size_t i = 0; i < P.size(); ++i) P.S[i] = Sn[i] + dt * r.dS[i];
  }
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d expect = R * S0 * R.transpose();
  const double J2_0 = 0.5 * S0.cwiseProduct(S0).sum(), J3_0 = S0.determinant();
  for (size_t i = 0; i < P.size(); ++i) {
    const Mat3& S = P.S[i];
    EXPECT_NEAR(0.5 * S.cwiseProduct(S).sum() / J2_0, 1.0, 1e-4) << i;
    EXPECT_NEAR(S.determinant() / J3_0, 1.0, 1e-4) << i;
    EXPECT_NEAR((S - expect).norm() / S0.norm(), 0.0, 1e-4) << i;  // co-rotated with the body
  }
}
