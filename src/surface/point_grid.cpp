/// \file
/// PointGrid: the uniform grid over points of the conforming surface's local pass (CSR buckets).

#include "surface/point_grid.hpp"

#include <algorithm>
#include <cmath>

namespace delmesh::conforming {

void PointGrid::reserve(std::size_t points) {
  // build() makes at most 2 n + 64 cells.
  start_.reserve(2 * points + 65);
  fill_.reserve(2 * points + 65);
  ids_.reserve(points);
  cell_of_.reserve(points);
}

void PointGrid::build(const std::vector<double>& xyz, const double lo[3], const double hi[3]) {
  n_ = xyz.size() / 3;
  double ext[3];
  double max_ext = 0;
  for (int k = 0; k < 3; ++k) {
    lo_[k] = lo[k];
    ext[k] = hi[k] - lo[k];
    max_ext = std::max(max_ext, ext[k]);
  }
  if (!(max_ext > 0)) max_ext = 1;
  const double target = 2.0 * double(std::max<std::size_t>(n_, 1)) + 64;
  const double vol = std::max(ext[0], 1e-9 * max_ext) * std::max(ext[1], 1e-9 * max_ext) *
                     std::max(ext[2], 1e-9 * max_ext);
  double h = std::cbrt(vol / target);
  for (;;) {
    double cells = 1;
    for (int k = 0; k < 3; ++k) cells *= std::floor(ext[k] / h) + 1;
    if (cells <= target) break;
    h *= 1.25;
  }
  inv_h_ = 1 / h;
  for (int k = 0; k < 3; ++k) dims_[k] = int(std::floor(ext[k] / h)) + 1;
  const std::size_t cells = std::size_t(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(cells + 1, 0);
  std::vector<u32>& cell_of = cell_of_;
  cell_of.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    const double* p = &xyz[3 * i];
    const std::size_t c =
        (std::size_t(cell_coord(p[2], 2)) * dims_[1] + cell_coord(p[1], 1)) * dims_[0] +
        cell_coord(p[0], 0);
    cell_of[i] = u32(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  ids_.resize(n_);
  std::vector<u32>& fill = fill_;
  fill.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n_; ++i) ids_[fill[cell_of[i]]++] = u32(i);
}

}  // namespace delmesh::conforming
