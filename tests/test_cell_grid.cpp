// Unit: the cell-linked-list neighbour search equals brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "sph/cell_grid.hpp"

using namespace crater;

namespace {
void compareWithBruteForce(bool flat_y) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Eigen::Vector3d> pos(3000);
  for (auto& p : pos) p = Eigen::Vector3d(u(rng), flat_y ? 0.0 : u(rng), u(rng));
  pos[10] = Eigen::Vector3d(40.0, 0.0, 3.0);   // far ejecta: clamped into edge cells
  pos[11] = Eigen::Vector3d(40.001, 0.0, 3.0);
  const double r = 0.009;
  CellGrid g;
  g.build(pos, r, flat_y);
  ASSERT_EQ(g.size(), pos.size());
  std::vector<std::set<uint32_t>> found(pos.size());
  for (size_t c = 0; c < g.cellCount(); ++c) {
    CellGrid::Ranges ranges;
    const int nr = g.neighbourRanges(c, ranges);
    for (uint32_t ki = g.cellStart(c); ki < g.cellStart(c + 1); ++ki)
      for (int q = 0; q < nr; ++q)
        for (uint32_t kj = ranges[q].begin; kj < ranges[q].end; ++kj) {
          const uint32_t i = g.original(ki), j = g.original(kj);
          if (i != j && (pos[i] - pos[j]).norm() < r) found[i].insert(j);
        }
  }
  size_t pairs = 0;
  for (size_t i = 0; i < pos.size(); ++i) {
    std::set<uint32_t> brute;
    for (size_t j = 0; j < pos.size(); ++j)
      if (i != j && (pos[i] - pos[j]).norm() < r) brute.insert(uint32_t(j));
    EXPECT_EQ(found[i], brute) << "point " << i;
    pairs += brute.size();
  }
  EXPECT_GT(pairs, 10000u);
  EXPECT_TRUE(found[10].count(11));
}
}  // namespace

TEST(CellGrid, EqualsBruteForce3D) { compareWithBruteForce(false); }
TEST(CellGrid, EqualsBruteForceFlat) { compareWithBruteForce(true); }
