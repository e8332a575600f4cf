#include "sph/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace crater {

void CellGrid::build(const std::vector<Eigen::Vector3d>& pos, double radius, bool flat_y) {
  cell_ = radius / kSub;
  flat_y_ = flat_y;
  const size_t n = pos.size();
  const double inv = 1.0 / cell_;
  // Window: bounding box, or the central 99% per axis when the box would hold too many cells.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(0.0), hi = lo;
  if (n > 0) {
    lo = hi = pos[0];
    for (const auto& p : pos) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  }
  auto cells = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    double c = 1.0;
    for (int d = 0; d < 3; ++d)
      if (!(flat_y && d == 1)) c *= std::floor((b[d] - a[d]) * inv) + 1.0;
    return c;
  };
  const double limit = 16.0 * double(n) + 4096.0;
  if (cells(lo, hi) > limit) {
    std::vector<double> q(n);
    for (int d = 0; d < 3; ++d) {
      for (size_t i = 0; i < n; ++i) q[i] = pos[i][d];
      const size_t k0 = n / 200, k1 = n - 1 - n / 200;
      std::nth_element(q.begin(), q.begin() + k0, q.end());
      lo[d] = q[k0] - 2.0 * cell_;
      std::nth_element(q.begin(), q.begin() + k1, q.end());
      hi[d] = q[k1] + 2.0 * cell_;
    }
  }
  lo_ = lo;
  for (int d = 0; d < 3; ++d) n_[d] = (flat_y && d == 1) ? 1 : int64_t(std::floor((hi[d] - lo[d]) * inv)) + 1;
  const size_t ncell = size_t(n_[0] * n_[1] * n_[2]);
  cell_of_.resize(n);
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) cell_of_[i] = uint32_t(cellOf(pos[i]));
  // Counting sort (stable: ties keep index order).
  cell_start_.assign(ncell + 1, 0);
  for (size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = uint32_t(i);
}

size_t CellGrid::cellOf(const Eigen::Vector3d& p) const {
  const double inv = 1.0 / cell_;
  int64_t c[3];
  for (int d = 0; d < 3; ++d) {
    const double f = (flat_y_ && d == 1) ? 0.0 : std::floor((p[d] - lo_[d]) * inv);
    c[d] = int64_t(std::clamp(f, 0.0, double(n_[d] - 1)));
  }
  return size_t((c[2] * n_[1] + c[1]) * n_[0] + c[0]);
}

int CellGrid::neighbourRanges(size_t c, Ranges& out) const {
  const int64_t ix = int64_t(c) % n_[0], iy = (int64_t(c) / n_[0]) % n_[1], iz = int64_t(c) / (n_[0] * n_[1]);
  const int64_t x0 = std::max<int64_t>(ix - kSub, 0), x1 = std::min<int64_t>(ix + kSub, n_[0] - 1);
  int count = 0;
  for (int64_t z = std::max<int64_t>(iz - kSub, 0); z <= std::min<int64_t>(iz + kSub, n_[2] - 1); ++z)
    for (int64_t y = std::max<int64_t>(iy - kSub, 0); y <= std::min<int64_t>(iy + kSub, n_[1] - 1); ++y) {
      const size_t row = size_t((z * n_[1] + y) * n_[0]);
      const uint32_t b = cell_start_[row + x0], e = cell_start_[row + x1 + 1];
      if (b != e) out[count++] = Range{b, e};
    }
  return count;
}

void CellGrid::neighbourRanges(size_t c, double reach, std::vector<Range>& out) const {
  out.clear();
  const int64_t m = int64_t(std::ceil(reach / cell_));
  const int64_t ix = int64_t(c) % n_[0], iy = (int64_t(c) / n_[0]) % n_[1], iz = int64_t(c) / (n_[0] * n_[1]);
  const int64_t x0 = std::max<int64_t>(ix - m, 0), x1 = std::min<int64_t>(ix + m, n_[0] - 1);
  for (int64_t z = std::max<int64_t>(iz - m, 0); z <= std::min<int64_t>(iz + m, n_[2] - 1); ++z)
    for (int64_t y = std::max<int64_t>(iy - m, 0); y <= std::min<int64_t>(iy + m, n_[1] - 1); ++y) {
      const size_t row = size_t((z * n_[1] + y) * n_[0]);
      const uint32_t b = cell_start_[row + x0], e = cell_start_[row + x1 + 1];
      if (b != e) out.push_back(Range{b, e});
    }
}

}  // namespace crater
