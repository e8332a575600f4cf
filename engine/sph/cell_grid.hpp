#pragma once
/// @file cell_grid.hpp
/// @brief Cell-linked-list neighbour search. Points are counting-sorted by cell (z, y, x order,
/// ties by index), so the x-adjacent cells of a row are one contiguous range of the sorted
/// order and every query visits candidates in the same order whatever the thread count.
#include <array>
#include <cstdint>
#include <vector>
#include <Eigen/Core>

namespace crater {

class CellGrid {
 public:
  /// A contiguous range [begin, end) of sorted positions.
  struct Range { uint32_t begin, end; };
  /// Cells per search radius: half-width cells cut the candidates of a query from 27 (2r)^3
  /// (cells of edge r) to 125 (r/2)^3 ~ 15.6 r^3.
  static constexpr int kSub = 2;
  static constexpr int kMaxRanges = (2 * kSub + 1) * (2 * kSub + 1);
  using Ranges = std::array<Range, kMaxRanges>;

  /// Sort points into cells of edge radius / kSub. `flat_y`: all points share one y layer (the
  /// r-z geometry). The dense cell window covers the points; when far outliers (ejecta) would
  /// make it too large it covers the central 99% and outliers are clamped into its edge cells,
  /// which keeps every query correct (distances are always checked), only slower for them.
  void build(const std::vector<Eigen::Vector3d>& pos, double radius, bool flat_y);

  size_t size() const { return order_.size(); }
  /// Original index of the point at sorted position k.
  uint32_t original(size_t k) const { return order_[k]; }
  /// Number of cells of the window; cell c holds sorted positions [cellStart(c), cellStart(c+1)).
  size_t cellCount() const { return cell_start_.size() - 1; }
  uint32_t cellStart(size_t c) const { return cell_start_[c]; }
  /// The candidate ranges (sorted positions) around cell c; returns their count.
  int neighbourRanges(size_t c, Ranges& out) const;
  /// The candidate ranges within `reach` of any point of cell c (a window of
  /// ceil(reach / cell) cells each way: a search wider than the grid's radius).
  void neighbourRanges(size_t c, double reach, std::vector<Range>& out) const;
  /// The cell a point p would be sorted into (clamped into the window as build does: the
  /// clamp only brings points closer, so a window around it still holds every point in reach).
  size_t cellOf(const Eigen::Vector3d& p) const;

 private:
  double cell_ = 1.0;
  bool flat_y_ = false;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  int64_t n_[3] = {1, 1, 1};
  std::vector<uint32_t> cell_of_;     // per point
  std::vector<uint32_t> order_;       // sorted position -> original index
  std::vector<uint32_t> cell_start_;  // cell -> first sorted position (+ end sentinel)
};

}  // namespace crater
