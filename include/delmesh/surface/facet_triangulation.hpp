#pragma once
/// \file
/// Triangulation of one planar polygonal facet (with holes) in its own plane (DESIGN.md §7).
///
/// A facet is given the way a PLC stores it (see delmesh/surface/plc.hpp): a global array of 3D
/// points, and loops of vertex indices in CSR form. A loop of three or more vertices is a closed
/// polygon (edges v_i v_{i+1} and v_{k-1} v_0), a loop of two vertices a segment inside the
/// facet, a loop of one vertex an isolated point inside it. Facet hole points (3D, in the
/// facet's plane) remove the regions of the facet they lie in, as in TetGen and Triangle.
///
/// Method: a robust normal by Newell's method (Newell 1972; Sutherland, Sproull & Schumacker
/// 1974), computed relative to the loop's first vertex, for the *reference loop*: the loop of
/// largest Newell area, i.e. the outer boundary. The facet is projected onto the coordinate
/// plane that drops the axis k of the largest normal component, keeping the coordinates
/// (k+1, k+2) mod 3 — a right-handed pair, so counterclockwise in the projection means a
/// normal with positive k component. Dropping a coordinate is exact (no rounding), and for a
/// planar facet it is an affine bijection of the facet's plane onto the coordinate plane, so the
/// combinatorics of the polygon (orientations, crossings, which vertices lie on which edges)
/// are preserved exactly; the 2D CDT (delmesh/surface/cdt2d.hpp) then decides everything with
/// exact predicates on the projected coordinates.
///
/// Orientation of the output: every triangle (a,b,c) has the orientation of the reference loop
/// in 3D, i.e. (b-a)x(c-a) points along the reference loop's Newell normal (the loop's vertices
/// turn counterclockwise around it). So a facet whose outer loop is counterclockwise seen from
/// outside a solid yields outward-facing triangles. Hole loops may have either orientation.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/surface/cdt2d.hpp"

namespace delmesh::surface {

/// What went wrong, for FacetError.
enum class FacetErrorKind {
  InvalidInput,      ///< bad array sizes or offsets, a vertex index out of range, non-finite data
  Degenerate,        ///< zero area: all vertices collinear (or fewer than three), or nothing
                     ///< left after removing the holes
  SelfIntersecting,  ///< two loop edges cross (loop_a/edge_a and loop_b/edge_b say which)
  NonPlanar,         ///< two distinct 3D points coincide in the projection (point_a, point_b)
};

/// Thrown by triangulate_facet(). Loop indices count loops of this facet (0-based); edge i of a
/// loop joins its vertices i and i+1 (mod the loop size). Unused fields are kNoIndex.
class FacetError : public Error {
 public:
  FacetError(FacetErrorKind error_kind, const std::string& what)
      : Error(ErrorKind::InvalidInput, what), reason(error_kind) {}
  FacetErrorKind reason;
  std::uint32_t loop_a = kNoIndex, edge_a = kNoIndex;
  std::uint32_t loop_b = kNoIndex, edge_b = kNoIndex;
  std::uint32_t point_a = kNoIndex, point_b = kNoIndex;  ///< global point indices (NonPlanar)
};

/// Result of triangulate_facet().
struct FacetTriangulation {
  /// 3 per triangle: global point indices, oriented like the reference loop (see above).
  std::vector<std::uint32_t> triangles;
  /// 3 per triangle: adjacency[3t+e] = 3t'+e' across edge e (opposite vertex e), kNoIndex on the
  /// facet boundary. Local numbering of delmesh/surface/cdt2d.hpp.
  std::vector<std::uint32_t> adjacency;
  /// 3 per triangle: for an edge lying on a loop edge, the position in `loop_vertices` of that
  /// loop edge's first vertex (so loop edge i of loop q is loop_offsets[q] + i); else kNoIndex.
  std::vector<std::uint32_t> edge_loop_edge;
  /// Newell normal of the reference loop: twice its vector area (not normalised).
  std::array<double, 3> normal{0, 0, 0};
  /// Coordinate dropped by the projection (0 = x, 1 = y, 2 = z).
  int dropped_axis = 2;
  /// Index (within this facet) of the reference loop.
  std::uint32_t reference_loop = 0;
  /// Loop vertices merged because they are the same 3D point as another one.
  std::size_t num_duplicates = 0;
};

/// Newell's vector area (twice the area vector) of the closed loop `loop` of indices into
/// `points` (3 doubles each), computed relative to the loop's first vertex so that large offsets
/// from the origin do not cancel it. Zero for fewer than three vertices.
std::array<double, 3> newell_normal(std::span<const double> points,
                                    std::span<const std::uint32_t> loop);

/// Triangulate one planar facet in its own plane.
///
/// \param points         #P*3 global coordinates.
/// \param loop_vertices  vertex indices (into points) of the loops.
/// \param loop_offsets   #L+1 increasing positions into loop_vertices: loop q is
///                       loop_vertices[loop_offsets[q] .. loop_offsets[q+1]); the first offset
///                       need not be 0 (pass a facet's slice of Plc::polygon_offsets directly).
/// \param holes          #H*3 hole point coordinates in the facet's plane.
/// \throws FacetError (see FacetErrorKind).
FacetTriangulation triangulate_facet(std::span<const double> points,
                                     std::span<const std::uint32_t> loop_vertices,
                                     std::span<const std::uint32_t> loop_offsets,
                                     std::span<const double> holes = {});

}  // namespace delmesh::surface
