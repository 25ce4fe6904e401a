#pragma once
/// \file
/// A uniform grid over points (CSR buckets), the spatial lookup of the conforming surface's
/// local pass: rebuilt in place as points are added, visited by box or ball (a superset of the
/// points inside, in cell order).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace delmesh::conforming {

using u32 = std::uint32_t;

/// Uniform grid over points, rebuilt when points are added (CSR buckets).
class PointGrid {
 public:
  void build(const std::vector<double>& xyz, const double lo[3], const double hi[3]);
  /// Room for builds over up to `points` points: the arrays, rebuilt as points are added, then
  /// stay in memory already touched instead of moving to fresh pages at each larger size.
  void reserve(std::size_t points);
  /// Calls f(point id) for points possibly within `radius` of `c` (a superset), until f
  /// returns false. Returns false when stopped early.
  template <class F>
  bool visit(const double* c, double radius, F&& f) const;
  /// The same for the points possibly in the box [lo, hi].
  template <class F>
  bool visit_box(const double lo[3], const double hi[3], F&& f) const;
  /// The points that visit_box(lo, hi) would visit and that lie in the cells of the box
  /// [lo2, hi2] (which hold every point in that box).
  template <class F>
  bool visit_cells_of_both(const double lo[3], const double hi[3], const double lo2[3],
                           const double hi2[3], F&& f) const;

 private:
  int cell_coord(double x, int axis) const;
  double lo_[3] = {0, 0, 0};
  double inv_h_ = 1;
  int dims_[3] = {1, 1, 1};
  std::vector<u32> start_, ids_;
  std::vector<u32> cell_of_, fill_;  ///< scratch of build()
  std::size_t n_ = 0;
};

inline int PointGrid::cell_coord(double x, int axis) const {
  const double f = (x - lo_[axis]) * inv_h_;
  if (!(f > 0)) return 0;
  if (f >= dims_[axis] - 1) return dims_[axis] - 1;
  return static_cast<int>(f);
}

template <class F>
bool PointGrid::visit(const double* c, double radius, F&& f) const {
  const double lo[3] = {c[0] - radius, c[1] - radius, c[2] - radius};
  const double hi[3] = {c[0] + radius, c[1] + radius, c[2] + radius};
  return visit_box(lo, hi, f);
}

template <class F>
bool PointGrid::visit_box(const double lo[3], const double hi[3], F&& f) const {
  int a[3], b[3];
  std::size_t cells = 1;
  for (int k = 0; k < 3; ++k) {
    a[k] = cell_coord(lo[k], k);
    b[k] = cell_coord(hi[k], k);
    if (b[k] < a[k]) return true;  // an empty box
    cells *= std::size_t(b[k] - a[k] + 1);
  }
  if (cells > n_) {
    for (u32 i : ids_) {
      if (!f(i)) return false;
    }
    return true;
  }
  for (int z = a[2]; z <= b[2]; ++z) {
    for (int y = a[1]; y <= b[1]; ++y) {
      // The cells of a row are consecutive in ids_: one run, in cell order.
      const std::size_t row = (std::size_t(z) * dims_[1] + y) * dims_[0];
      const u32 end = start_[row + b[0] + 1];
      for (u32 k = start_[row + a[0]]; k < end; ++k) {
        if (!f(ids_[k])) return false;
      }
    }
  }
  return true;
}

template <class F>
bool PointGrid::visit_cells_of_both(const double lo[3], const double hi[3], const double lo2[3],
                                    const double hi2[3], F&& f) const {
  int a[3], b[3];
  std::size_t cells = 1;
  for (int k = 0; k < 3; ++k) {
    a[k] = cell_coord(lo[k], k);
    b[k] = cell_coord(hi[k], k);
    cells *= std::size_t(b[k] - a[k] + 1);
  }
  if (cells > n_) return visit_box(lo2, hi2, f);  // visit_box(lo, hi) would visit every point
  for (int k = 0; k < 3; ++k) {
    a[k] = std::max(a[k], cell_coord(lo2[k], k));
    b[k] = std::min(b[k], cell_coord(hi2[k], k));
    if (b[k] < a[k]) return true;
  }
  for (int z = a[2]; z <= b[2]; ++z) {
    for (int y = a[1]; y <= b[1]; ++y) {
      // The cells of a row are consecutive in ids_: one run, in cell order.
      const std::size_t row = (std::size_t(z) * dims_[1] + y) * dims_[0];
      const u32 end = start_[row + b[0] + 1];
      for (u32 k = start_[row + a[0]]; k < end; ++k) {
        if (!f(ids_[k])) return false;
      }
    }
  }
  return true;
}

}  // namespace delmesh::conforming
