#pragma once
/// \file
/// Delaunay tetrahedralization of a point set by Bowyer–Watson insertion (DESIGN.md §5).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

struct DelaunayOptions {
  /// Sort points along a Hilbert curve within BRIO rounds before insertion (default on).
  bool spatial_sort = true;
  /// Seed of the randomisation (BRIO rounds, walk face order); equal seeds give equal meshes.
  std::uint64_t seed = 0x5eed;
  /// Tet slots reserved up front per distinct point. Uniform points need about 6.77 (plus the
  /// hull's ghosts); fewer are fine for flat or spherical sets. Beyond the reservation the arrays
  /// grow by a quarter at a time, which briefly holds both copies (a higher peak).
  double reserve_tets_per_point = 6.85;
  /// Called with (points inserted, total) now and then during long runs; may be empty.
  std::function<void(std::size_t, std::size_t)> progress;
};

struct DelaunayStats {
  std::size_t num_points = 0;      ///< input points
  std::size_t num_duplicates = 0;  ///< input points equal to an earlier one
  std::size_t num_real_tets = 0;   ///< tets of the result without the vertex at infinity
  std::size_t num_ghost_tets = 0;  ///< ghost tets closing the convex hull (= hull triangles)
  double sort_seconds = 0;         ///< duplicate detection + BRIO/Hilbert order
  double insert_seconds = 0;       ///< initial tet + Bowyer–Watson insertion + renumbering
  /// Bytes allocated (vector capacities of the mesh and of the kernel's working buffers) at the
  /// peak, i.e. during insertion; divide by the number of tets for the per-tet footprint.
  std::size_t peak_bytes = 0;
  /// Exact-stage fallbacks of the inline filters (orient3d / insphere), for tuning.
  std::size_t exact_orient_calls = 0;
  std::size_t exact_insphere_calls = 0;
  std::size_t walk_steps = 0;     ///< tets visited by point location, over all points
  std::size_t cavity_tets = 0;    ///< tets deleted by all insertions
  std::size_t outside_tests = 0;  ///< tets tested and found not in conflict, over all insertions
};

/// Raised for input that is not a point set (non-finite coordinates, size not a multiple of 3)
/// or that the exact predicates cannot handle (a coordinate outside geom::coordinate_in_range).
class InvalidInputError : public Error {
 public:
  explicit InvalidInputError(const std::string& what) : Error(ErrorKind::InvalidInput, what) {}
};

struct DelaunayResult {
  /// Vertices are the input points, in input order (vertex i = point i). Real tets plus ghost
  /// tets on kGhost closing the convex hull. Duplicates are vertices of no tet.
  TetMesh mesh;
  /// duplicate_of[i] = i for a distinct point, else the index of its first copy.
  std::vector<VertexId> duplicate_of;
  DelaunayStats stats;
};

/// Raised when the points span no volume (fewer than four distinct points, or all coplanar).
class DegenerateInputError : public Error {
 public:
  explicit DegenerateInputError(const std::string& what) : Error(ErrorKind::Degenerate, what) {}
};

/// Delaunay tetrahedralization of `xyz` (3 doubles per point). Ties (cospherical points) are
/// broken by Simulation of Simplicity ordered by point index, so the result is unique.
/// Throws DegenerateInputError when there is no tetrahedron to build, InvalidInputError for
/// non-finite or out-of-range coordinates or a size that is not a multiple of 3.
DelaunayResult delaunay(std::span<const double> xyz, const DelaunayOptions& options = {});

}  // namespace delmesh
