// Close pairs of points through a uniform grid of cells as wide as the search radius: each
// point looks only at the 27 cells around its own. Used where an x-sorted sweep degenerates
// (a thin plate's mid-surface has thousands of points in every x strip).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace mhx::medial::detail {

class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3d>& points, double cell) : points_(points), cell_(cell) {
    std::vector<std::pair<Key, int>> keyed(points.size());
    for (size_t i = 0; i < points.size(); ++i) keyed[i] = {key(points[i]), static_cast<int>(i)};
    std::sort(keyed.begin(), keyed.end());
    for (size_t i = 0; i < keyed.size(); ++i) {
      if (i == 0 || keyed[i].first != keyed[i - 1].first) cells_.push_back({keyed[i].first, static_cast<int>(i), 0});
      cells_.back().end = static_cast<int>(i) + 1;
      order_.push_back(keyed[i].second);
    }
  }

  /// Calls fn(i, j) once for every pair of points closer than the cell size, with i < j.
  /// The order of the calls depends only on the points.
  template <class Fn>
  void for_each_close_pair(Fn fn) const {
    const double r2 = cell_ * cell_;
    for (size_t c = 0; c < cells_.size(); ++c) {
      const Cell& a = cells_[c];
      // The cell itself and the 13 neighbours after it in key order: each pair of cells once.
      for (long dx = 0; dx <= 1; ++dx)
        for (long dy = dx == 0 ? 0 : -1; dy <= 1; ++dy)
          for (long dz = (dx == 0 && dy == 0) ? 0 : -1; dz <= 1; ++dz) {
            const Key nk{a.key[0] + dx, a.key[1] + dy, a.key[2] + dz};
            const Cell* b = &a;
            if (dx != 0 || dy != 0 || dz != 0) {
              auto it = std::lower_bound(cells_.begin() + c, cells_.end(), nk, [](const Cell& x, const Key& k) { return x.key < k; });
              if (it == cells_.end() || it->key != nk) continue;
              b = &*it;
            }
            for (int i = a.begin; i < a.end; ++i)
              for (int j = b == &a ? i + 1 : b->begin; j < b->end; ++j) {
                const int p = order_[i], q = order_[j];
                if ((points_[p] - points_[q]).squaredNorm() < r2) fn(std::min(p, q), std::max(p, q));
              }
          }
    }
  }

 private:
  using Key = std::array<long, 3>;
  struct Cell {
    Key key;
    int begin, end;  ///< range in order_
  };
  Key key(const Eigen::Vector3d& p) const {
    return {static_cast<long>(std::floor(p.x() / cell_)), static_cast<long>(std::floor(p.y() / cell_)),
            static_cast<long>(std::floor(p.z() / cell_))};
  }
  const std::vector<Eigen::Vector3d>& points_;
  double cell_;
  std::vector<int> order_;  ///< point indices sorted by cell
  std::vector<Cell> cells_; ///< non-empty cells in key order
};

}  // namespace mhx::medial::detail
