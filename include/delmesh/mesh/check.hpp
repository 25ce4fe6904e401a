#pragma once
/// \file
/// The library's validity checker (DESIGN.md §12). Every test that makes a mesh calls it.

#include <array>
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
///
/// Open faces (`tet_adjacent == kNone`) are allowed here, so sub-meshes (a cavity, a region) can
/// be checked; `check_point_set_triangulation` requires the mesh to be closed by ghosts. The
/// scratch flag `kTetMarked` must be clear on every tet (algorithms clear it after use).
/// Linear time and memory (one byte per tet slot, one per vertex).
///
/// Each error line starts with a fixed key naming the kind of problem, followed by the tet ids,
/// faces and vertex ids involved:
///   "size:", "free list:", "flags:", "vertex id:", "repeated vertex:", "adjacency:",
///   "asymmetric adjacency:", "face mismatch:", "vertex hint:"            (Topology)
///   "coordinates:", "inverted tet:", "ghost:"                              (Geometry)
///   "not Delaunay:"                                                        (Delaunay)
CheckResult check(const TetMesh& mesh, CheckLevel level = CheckLevel::Delaunay);

/// Maximum number of error lines a CheckResult records before it sets `truncated`.
inline constexpr std::size_t kMaxCheckErrors = 20;

/// Additional checks for the Delaunay tetrahedralization of a point set (ghost tets closing the
/// convex hull): the hull is closed by ghosts and convex, every distinct input point is a vertex
/// of some tet, duplicates (duplicate_of[i] != i) are not, and the total volume of real tets
/// equals the convex hull's volume computed independently.
///
/// Runs the Topology level of `check` first (and stops there if it fails); callers wanting the
/// Geometry and Delaunay levels call `check` as well. Error keys: "coordinates:",
/// "duplicate_of:", "open face:", "empty:", "hull:", "convexity:", "bounding box:",
/// "unused point:", "used duplicate:", "volume:". The convex hull volume comes from
/// `convex_hull_volume`, an incremental hull that shares nothing with the Delaunay kernel but
/// the exact orient3d; the two volumes must agree to a relative 1e-9. Besides the hull's
/// convexity across every hull edge, its surface must be one connected sphere (V - E + F = 2),
/// which together with the volume rules out a hull covered twice. O(n log n) (points marked
/// distinct are sorted to verify they are).
CheckResult check_point_set_triangulation(const TetMesh& mesh,
                                          std::span<const VertexId> duplicate_of);

/// Volume of the convex hull of `xyz` (3 doubles per point), by Quickhull (Barber, Dobkin &
/// Huhdanpaa 1996) with exact orient3d for every visibility decision, so degenerate input
/// (coplanar, cospherical, duplicate points) needs no tolerance. Returns 0 when the points span
/// no volume. The checker's independent reference; O(n log n) expected.
double convex_hull_volume(std::span<const double> xyz);

/// The real (non-ghost, live) tets of `mesh` in a canonical form, for comparing meshes tet for
/// tet: each tet's vertices are permuted evenly (orientation kept) so that the smallest id comes
/// first and the smallest of the other three second; the list is sorted.
std::vector<std::array<VertexId, 4>> canonical_tets(const TetMesh& mesh);

}  // namespace delmesh
