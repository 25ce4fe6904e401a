#pragma once
/// \file
/// Two-dimensional constrained Delaunay triangulation (CDT) of a planar straight-line graph,
/// with holes — the facet triangulator of the surface layer (DESIGN.md §7).
///
/// Input: points (flat x,y), constraint segments (pairs of point indices) and hole seed points.
/// Output: counterclockwise triangles (index triples into the input points) covering the domain:
/// the part of the plane enclosed by segments, minus every region reachable from a hole seed
/// without crossing a segment (the semantics of Triangle's `-p` switch with holes).
///
/// Algorithm (see docs/cdt2d.md):
///  1. points sorted along a Hilbert curve, inserted one by one with Bowyer–Watson (Bowyer 1981,
///     Watson 1981) into a triangulation closed by ghost triangles on a vertex at infinity;
///     location by a visibility walk from the previous insertion;
///  2. each segment inserted by Anglada's algorithm (Anglada 1997, "An improved incremental
///     algorithm for constructing restricted Delaunay triangulations"): the triangles crossed by
///     the segment are removed and the two pseudo-polygons on either side are retriangulated
///     by constrained Delaunay recursion; a segment passing exactly through a vertex is split
///     there (exact orient2d == 0);
///  3. triangles outside the domain are removed by flood fills that do not cross segments:
///     from the ghost triangles (outside the outer boundary) and from each hole seed.
///
/// Every geometric decision is an exact predicate of delmesh/geom/predicates.hpp; ties in the
/// Delaunay criterion are broken by Simulation of Simplicity over the input point indices, so
/// cocircular input gives one deterministic triangulation.
///
/// Local numbering of a triangle t (the one convention of this file and its sources):
///
///                 v2
///                 /\               tri_vertices[3t+i] = v_i, counterclockwise:
///                /  \                orient2d(v0,v1,v2) > 0.
///            e1 /    \ e0          Edge e is the edge opposite vertex e, i.e. (v_{e+1}, v_{e+2})
///              /  t   \              (indices mod 3), directed so the triangle is on its left.
///             /        \           tri_adjacent[3t+e] = 3t'+e' : edge e of t is edge e' of t'
///           v0----------v1           (the same edge, traversed the other way). `adj / 3` is the
///                 e2                 neighbour, `adj % 3` its edge.
///
/// Inside the implementation a ghost triangle has the vertex at infinity as v2; its edge e2,
/// (v0,v1), is a convex hull edge with the hull on its right.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"

namespace delmesh::surface {

/// "No index": no neighbour, no segment, no point.
inline constexpr std::uint32_t kNoIndex = 0xFFFFFFFFu;

/// Options of cdt2d(). Defaults give Triangle's `-p` behaviour.
struct Cdt2dOptions {
  /// Keep every triangle of the convex hull that is not removed by a hole seed (Triangle's `-c`).
  /// When false (default), triangles reachable from outside the convex hull without crossing a
  /// segment are removed too.
  bool keep_convex_hull = false;
  /// When true, cdt2d() fills `Cdt2dResult::adjacency` and `Cdt2dResult::edge_segment`.
  bool want_adjacency = true;
};

/// What went wrong, for Cdt2dError.
enum class Cdt2dErrorKind {
  InvalidInput,          ///< odd array sizes, a segment index out of range, a coordinate that is
                         ///< not finite or outside geom::coordinate_in_range()
  IntersectingSegments,  ///< two segments cross at a point that is not a vertex
  Internal,              ///< an invariant of the triangulation broke (a bug: please report)
};

/// Thrown by cdt2d(). `segment_a`/`segment_b` are input segment indices (kNoIndex when not
/// applicable); for IntersectingSegments both are set.
class Cdt2dError : public Error {
 public:
  Cdt2dError(Cdt2dErrorKind kind, const std::string& what, std::uint32_t segment_a = kNoIndex,
             std::uint32_t segment_b = kNoIndex)
      : Error(ErrorKind::InvalidInput, what),
        reason_(kind),
        segment_a_(segment_a),
        segment_b_(segment_b) {}
  Cdt2dErrorKind reason() const { return reason_; }
  std::uint32_t segment_a() const { return segment_a_; }
  std::uint32_t segment_b() const { return segment_b_; }

 private:
  Cdt2dErrorKind reason_;
  std::uint32_t segment_a_;
  std::uint32_t segment_b_;
};

/// Result of cdt2d(). Indices refer to the input points; a duplicated point is represented by
/// its first copy (smallest index) everywhere.
struct Cdt2dResult {
  /// 3 per triangle, counterclockwise (exact orient2d > 0).
  std::vector<std::uint32_t> triangles;
  /// 3 per triangle, the local numbering above: adjacency[3t+e] = 3t'+e', or kNoIndex on the
  /// domain boundary. Empty unless Cdt2dOptions::want_adjacency.
  std::vector<std::uint32_t> adjacency;
  /// 3 per triangle: the input segment that edge e of t lies on, or kNoIndex. When several input
  /// segments overlap on an edge, the smallest index. Empty unless want_adjacency.
  std::vector<std::uint32_t> edge_segment;
  /// One per input point: the index representing it (itself unless it duplicates an earlier one).
  std::vector<std::uint32_t> representative;
  /// Number of input points that duplicated an earlier point and were merged into it.
  std::size_t num_duplicates = 0;
  /// Input segments whose two endpoints are the same point (after merging duplicates); ignored.
  std::vector<std::uint32_t> degenerate_segments;
  /// Input segments that were split at vertices lying exactly on them (exact orient2d == 0).
  std::size_t num_split_segments = 0;
  /// True when all the (distinct) input points are collinear, or fewer than three: no
  /// triangles.
  bool collinear = false;
};

/// Constrained Delaunay triangulation of a planar straight-line graph with holes.
///
/// \param points    #P*2 coordinates, x0 y0 x1 y1 ...; each 0 or of magnitude within
///                  [geom::kMinNonzeroCoordinate, geom::kMaxCoordinate] (exact predicates).
/// \param segments  #S*2 point indices, a0 b0 a1 b1 ...
/// \param holes     #H*2 coordinates of hole seeds. A seed outside the convex hull is ignored.
/// \throws Cdt2dError for invalid input and for crossing segments (naming the two segments).
///
/// Expected O(n log n) for the points; segment insertion is linear in the number of triangles
/// each segment crosses (quadratic worst case in the pseudo-polygon size).
Cdt2dResult cdt2d(std::span<const double> points, std::span<const std::uint32_t> segments,
                  std::span<const double> holes = {}, const Cdt2dOptions& options = {});

}  // namespace delmesh::surface
