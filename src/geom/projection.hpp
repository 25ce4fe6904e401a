#pragma once
/// \file
/// The coordinate plane a planar figure is projected on for two-dimensional predicates.
/// Not installed.

#include <array>
#include <cmath>

namespace delmesh::geom {

/// The coordinate of largest magnitude of the normal n (the first of equal ones): the axis a
/// projection drops to map a plane of normal n onto the coordinate plane most nearly parallel
/// to it, which keeps its two-dimensional predicates farthest from degenerate.
inline int dominant_axis(const std::array<double, 3>& n) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::fabs(n[i]) > std::fabs(n[k])) k = i;
  return k;
}

}  // namespace delmesh::geom
