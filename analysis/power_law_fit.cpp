#include "power_law_fit.hpp"

#include <cmath>
#include <stdexcept>
#include <Eigen/Dense>

namespace crater::analysis {

LineFit fitLine(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  const size_t n = x.size();
  if (y.size() != n || (!w.empty() && w.size() != n)) throw std::invalid_argument("fitLine: x, y and w differ in length");
  if (n < 2) throw std::invalid_argument("fitLine: needs at least 2 points");
  Eigen::MatrixXd A(n, 2);
  Eigen::VectorXd b(n), W(n);
  for (size_t i = 0; i < n; ++i) {
    A(i, 0) = 1.0;
    A(i, 1) = x[i];
    b(i) = y[i];
    W(i) = w.empty() ? 1.0 : w[i];
    if (!(W(i) > 0.0)) throw std::invalid_argument("fitLine: weights must be positive");
  }
  // Normal equations in a numerically safe form: QR of sqrt(W) A.
  const Eigen::VectorXd sw = W.cwiseSqrt();
  const Eigen::MatrixXd As = sw.asDiagonal() * A;
  const Eigen::VectorXd bs = sw.asDiagonal() * b;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(As);
  if (qr.rank() < 2) throw std::invalid_argument("fitLine: x values are all equal");
  const Eigen::Vector2d p = qr.solve(bs);
  const Eigen::VectorXd r = bs - As * p;
  LineFit f;
  f.intercept = p(0);
  f.slope = p(1);
  f.n = int(n);
  f.residual_rms = std::sqrt(r.squaredNorm() / W.sum());
  if (n > 2) {
    const double s2 = r.squaredNorm() / double(n - 2);
    const Eigen::Matrix2d cov = s2 * (As.transpose() * As).inverse();
    f.se_intercept = std::sqrt(cov(0, 0));
    f.se_slope = std::sqrt(cov(1, 1));
    f.cov = cov(0, 1);
  }
  return f;
}

double PowerLawFit::coefficient() const { return std::pow(10.0, log10_coefficient); }
double PowerLawFit::operator()(double x) const { return coefficient() * std::pow(x, exponent); }

PowerLawFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  std::vector<double> lx(x.size()), ly(y.size());
  for (size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0) || !(i < y.size() && y[i] > 0.0)) throw std::invalid_argument("fitPowerLaw: x and y must be positive");
    lx[i] = std::log10(x[i]);
    ly[i] = std::log10(y[i]);
  }
  const LineFit l = fitLine(lx, ly, w);
  PowerLawFit f;
  f.log10_coefficient = l.intercept;
  f.exponent = l.slope;
  f.se_log10_coefficient = l.se_intercept;
  f.se_exponent = l.se_slope;
  f.cov = l.cov;
  f.n = l.n;
  return f;
}

}  // namespace crater::analysis
