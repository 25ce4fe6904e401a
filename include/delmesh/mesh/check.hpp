#pragma once
/// \file
/// The library's validity checker (DESIGN.md §12). Every test that makes a mesh calls it.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

/// How much to check; each level includes the ones before it.
enum class CheckLevel {
  Topology,  ///< sizes, vertex ids in range, adjacency symmetric and matching face vertices,
             ///< vertex hints point at live incident tets, free list consistent
  Geometry,  ///< + every real tet positively oriented (exact orient3d)
  Delaunay,  ///< + local Delaunay across every interior face (exact SoS insphere)
};

struct CheckResult {
  std::vector<std::string> errors;  ///< one line per problem found (capped, see `truncated`)
  bool truncated = false;           ///< more problems than were recorded
  bool ok() const { return errors.empty(); }
  explicit operator bool() const { return ok(); }
  /// All errors, one per line.
  std::string message() const;
};

/// Check a TetMesh. Never throws for a malformed mesh: problems are returned.
CheckResult check(const TetMesh& mesh, CheckLevel level = CheckLevel::Delaunay);

/// Additional checks for the Delaunay tetrahedralization of a point set (ghost tets closing the
/// convex hull): the hull is closed by ghosts and convex, every distinct input point is a vertex
/// of some tet, duplicates (duplicate_of[i] != i) are not, and the total volume of real tets
/// equals the convex hull's volume computed independently.
CheckResult check_point_set_triangulation(const TetMesh& mesh,
                                          std::span<const VertexId> duplicate_of);

}  // namespace delmesh
