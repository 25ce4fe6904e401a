#pragma once
/// \file
/// Exact triangle-triangle intersection tests and the AABB-tree self-intersection search used by
/// check_plc (surface/plc_check.hpp).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace delmesh::plc_check_detail {

/// Closed intersection of two non-degenerate triangles that may share vertices (by index):
/// true when they meet anywhere except at their shared vertices and along their shared edge.
/// `p` and `q` are vertex indices into `points` (3 doubles per point). Exact.
/// Cheap exact rejections first (plane sides decided by orient3d's floating-point filter, a
/// separating edge line in a coordinate projection), then triangles_intersect_improperly_exact.
bool triangles_intersect_improperly(const double* points, const std::uint32_t* p,
                                    const std::uint32_t* q);

/// The same answer without the cheap rejections (the reference of the tests).
bool triangles_intersect_improperly_exact(const double* points, const std::uint32_t* p,
                                          const std::uint32_t* q);

/// Calls `report(i, j)` (i < j) for every pair of triangles of different groups that intersect
/// improperly. `triangles`: 3 vertex indices per triangle; `group`: one id per triangle (pairs in
/// one group are not tested). Candidate pairs: the overlapping boxes, from an AABB tree over the
/// triangles' boxes descended against itself.
/// Returns the number of pairs tested exactly.
std::size_t find_intersecting_triangles(
    const double* points, const std::vector<std::uint32_t>& triangles,
    const std::vector<std::uint32_t>& group,
    const std::function<void(std::uint32_t, std::uint32_t)>& report);

}  // namespace delmesh::plc_check_detail
