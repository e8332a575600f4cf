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

// The variable-h search (neighbour_list.cpp) keeps each class of h in a grid of its own and
// queries it from points that are not in it, as wide as the class needs: a window of
// neighbourRanges(cellOf(p), reach) must hold every grid point within reach of any point p,
// ejecta clamped into the edge cells and queries from far outside the window included.
TEST(CellGrid, AWideWindowAroundAnyPointHoldsEveryGridPointInReach) {
  for (bool flat_y : {false, true}) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    std::vector<Eigen::Vector3d> pos(2000), queries(300);
    for (auto& p : pos) p = Eigen::Vector3d(u(rng), flat_y ? 0.0 : u(rng), u(rng));
    for (auto& p : queries) p = Eigen::Vector3d(1.2 * u(rng), flat_y ? 0.0 : 1.2 * u(rng), 1.2 * u(rng));
    pos[7] = Eigen::Vector3d(40.0, 0.0, 3.0);  // far ejecta
    queries[0] = Eigen::Vector3d(40.02, 0.0, 3.0);
    const double cell_radius = 0.006, reach = 0.021;  // a coarse class seen from a fine particle
    CellGrid g;
    g.build(pos, cell_radius, flat_y);
    std::vector<CellGrid::Range> ranges;
    size_t pairs = 0;
    for (size_t q = 0; q < queries.size(); ++q) {
      std::set<uint32_t> found, brute;
      g.neighbourRanges(g.cellOf(queries[q]), reach, ranges);
      for (const auto& r : ranges)
        for (uint32_t k = r.begin; k < r.end; ++k)
          if ((pos[g.original(k)] - queries[q]).norm() < reach) found.insert(g.original(k));
      for (size_t j = 0; j < pos.size(); ++j)
        if ((pos[j] - queries[q]).norm() < reach) brute.insert(uint32_t(j));
      EXPECT_EQ(found, brute) << "query " << q << (flat_y ? " flat" : " 3d");
      pairs += brute.size();
    }
    EXPECT_GT(pairs, 1000u);
  }
}
