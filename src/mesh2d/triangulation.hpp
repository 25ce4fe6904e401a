#pragma once
/// \file
/// The 2D layer's triangulation: struct of arrays with 32-bit indices, closed over the convex
/// hull by ghost triangles on a vertex at infinity (kGhost), so that insertion outside the hull
/// needs no special case. Insertion is Lawson's: split the triangle (or the edge) that contains
/// the point, then flip every edge that is not locally Delaunay and not constrained; the result
/// is the constrained Delaunay triangulation of the vertices and the constrained edges
/// (Lee & Lin 1986; Chew 1989). Every decision is an exact predicate of geom; incircle ties are
/// broken by Simulation of Simplicity over vertex indices, so cocircular points give one answer.
///
/// Local numbering (vertices counterclockwise; edge i is opposite vertex i; half-edge 3t+i):
///
///             v2
///            /  \      .
///       e1  /    \  e0          e0 = (v1, v2)
///          /      \    .        e1 = (v2, v0)
///        v0 ------ v1           e2 = (v0, v1)
///             e2
///
/// adj[3t+i] = 3t'+i': the same edge seen from the neighbour t' (so crossing an edge is one load).
/// A ghost triangle (x, y, kGhost) stands on the hull edge x->y; the real triangle across it has
/// the edge y->x. Its "circumcircle" is the open half-plane left of x->y plus the open segment xy.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh2d/pslg.hpp"

namespace delmesh::mesh2d::detail {

inline constexpr Index kGhost = 0xFFFFFFFEu;
/// No segment on this half-edge.
inline constexpr int kNoSegment = std::numeric_limits<int>::min();
/// Triangle tags: kDead for a free slot, kOutside for exterior, hole and ghost triangles;
/// tags >= 0 are regions (0: the domain without a region point; r+1: Pslg::regions[r]).
inline constexpr int kDead = -2;
inline constexpr int kOutside = -1;

/// What a vertex is, for the segment-splitting and small-angle rules of refinement.
enum class VertexKind : std::uint8_t { Input, Segment, Free };

inline Index next3(Index i) {
  return i == 2 ? 0 : i + 1;
}
inline Index prev3(Index i) {
  return i == 0 ? 2 : i - 1;
}

class Triangulation {
 public:
  // Vertices.
  std::vector<double> xy;
  std::vector<Index> vtri;  ///< a live triangle containing the vertex
  std::vector<VertexKind> vkind;
  std::vector<Index> vseg;  ///< Segment vertices: the input segment they lie on
  // Triangles.
  std::vector<Index> tv;   ///< 3 per triangle
  std::vector<Index> adj;  ///< 3 per triangle: half-edge across
  std::vector<int> seg;    ///< 3 per triangle: segment id of the edge, or kNoSegment
  std::vector<int> tag;    ///< per triangle (kDead, kOutside, region)

  std::size_t num_vertices() const { return xy.size() / 2; }
  std::size_t num_slots() const { return tag.size(); }
  const double* pt(Index v) const { return &xy[2 * std::size_t(v)]; }
  bool ghost(Index t) const {
    return tv[3 * t] == kGhost || tv[3 * t + 1] == kGhost || tv[3 * t + 2] == kGhost;
  }
  bool alive(Index t) const { return tag[t] != kDead; }
  Index org(Index h) const { return tv[3 * (h / 3) + next3(h % 3)]; }  ///< first vertex of h
  Index dst(Index h) const { return tv[3 * (h / 3) + prev3(h % 3)]; }  ///< second vertex of h
  Index apex(Index h) const { return tv[h]; }

  Index add_vertex(double x, double y, VertexKind kind, Index on_segment = kNone);

  /// Triangle (a, b, c) in a fresh or recycled slot; adjacency left unset.
  Index new_triangle(Index a, Index b, Index c, int t_tag);
  void free_triangle(Index t);
  void link(Index h1, Index h2) {
    adj[h1] = h2;
    adj[h2] = h1;
  }

  /// Delaunay triangulation of `order` (vertex ids, spatially sorted). Duplicates (exactly equal
  /// coordinates) are not inserted; dup[v] names the vertex they coincide with. Throws
  /// Input2DError when all points are collinear.
  void build_delaunay(const std::vector<Index>& order, std::vector<Index>& dup);

  /// Location of a point: the triangle that contains it (closed), and the half-edge it lies on
  /// (kNone when it is strictly inside), or the vertex it coincides with.
  struct Location {
    Index tri = kNone;
    Index edge = kNone;
    Index vertex = kNone;
  };
  /// Visibility walk from triangle `start` (exact orient2d); valid on Delaunay triangulations.
  Location locate(const double* p, Index start) const;

  /// Result of a straight walk from a point of triangle `start` to `p`.
  struct Walk {
    Index tri = kNone;      ///< triangle containing p (kNone when blocked or outside)
    Index blocked = kNone;  ///< constrained half-edge the walk crossed first
  };
  /// Straight-line walk from `from` (inside `start`) to `p`, stopping at constrained edges.
  Walk walk_straight(Index start, const double* from, const double* p) const;

  /// Insert vertex v (already added) into triangle t / onto half-edge h, then flip.
  void insert_in_triangle(Index t, Index v);
  void insert_on_edge(Index h, Index v);

  /// The edge from a to b as a half-edge of a real triangle, or kNone.
  Index find_edge(Index a, Index b) const;

  /// Insert the constrained segment a-b with id `segment_id`. Vertices exactly on the segment
  /// split it; crossing constrained edges are split at the intersection (new vertices, counted
  /// in `intersections`).
  void insert_segment(Index a, Index b, int segment_id, std::size_t& intersections);

  /// Undo log for refinement's tentative insertions (Triangle's "deletevertex" by flips).
  void begin_transaction();
  void commit();
  void rollback();

  /// Structural self-check for debugging: adjacency symmetric, vertices consistent across
  /// edges, real triangles counterclockwise. Returns the first problem, or "".
  std::string validate() const;

  /// Stack of half-edges to legalize (opposite the new vertex), reused.
  std::vector<Index> flip_stack;

 private:
  bool in_circle(Index h) const;  ///< is the apex across h inside the circle of h's triangle
  void flip(Index h);
  void legalize(Index v);
  void save(Index t);
  void set_vtri(Index v, Index t);
  Index alloc_slot();

  struct Snapshot {
    Index slot;
    Index v[3], a[3];
    int s[3];
    int tag;
  };
  bool txn_ = false;
  /// After build_delaunay: the hull is fixed (its edges are, or bound, the domain), so ghost
  /// edges never flip. A split point rounded a hair outside a hull edge would otherwise make
  /// the hull flip into slivers outside the constrained boundary.
  bool hull_frozen_ = false;
  std::vector<Snapshot> log_;
  std::vector<Index> log_alloc_;
  std::vector<std::pair<Index, Index>> log_vtri_;
  std::size_t txn_vertices_ = 0;
  std::vector<Index> free_;
  Index last_ = kNone;  ///< last triangle created, where the next walk starts
};

}  // namespace delmesh::mesh2d::detail
