#pragma once
/// \file
/// What smoothing and perturbation share (smooth.cpp, perturb.cpp): the frame in which a vertex
/// may move and the evaluation of its star's worst dihedral angle at a trial position.
///
/// A move is written in frame coordinates y (3, 2 or 1 of them for a Free, Facet or Segment
/// vertex): x(y) = origin + y0 b0 + y1 b1 + y2 b2. The basis of a facet whose normal is a
/// coordinate axis is made of the two other axes, so the facet's coordinate of x is the
/// origin's, bit for bit (the other terms add exact zeros); a segment along an axis likewise
/// keeps its two constant coordinates.
#include <array>
#include <vector>

#include "delmesh/geom/constructions.hpp"
#include "improve/improve_detail.hpp"

namespace delmesh::improve_detail {

/// A vertex move is accepted only when the star's worst angle rises by more than this
/// (degrees). Where that angle is pinned near zero by a degenerate configuration the vertex
/// cannot change (e.g. an almost collinear input triangle), its computed value and gradient are
/// rounding noise; without a floor, moves chasing that noise could slide a vertex onto a
/// neighbour and leave surface triangles of zero area.
inline constexpr double kMinMoveGainDegrees = 1e-6;

struct VertexMove {
  VertexId v = kNone;
  int dim = 0;  ///< 3 Free, 2 Facet, 1 Segment, 0 Fixed (no move)
  geom::Vec3 origin{};
  std::array<geom::Vec3, 3> basis{};
  /// Segment: the move parameter stays strictly inside (lo, hi) (the neighbours along the line).
  double lo = 0, hi = 0;
  /// Shortest edge of v's star incident to v.
  double shortest_edge = 0;
  /// The star's tets as four point pointers each; v's slot is filled in by `worst_at`.
  std::vector<std::array<const double*, 4>> tets;
  std::vector<int> slot;  ///< per tet: v's local index

  geom::Vec3 position(const double* y) const;
  bool admissible(const double* y) const;
  /// Smallest dihedral angle (degrees) of the star with v at x; 0 if any tet is not positively
  /// oriented (exact orient3d). The scan stops at the first tet at or below `cut`: a value at or
  /// below `cut` says only that x is no better than that; a value above it is exact. The tet
  /// that stopped the last scan is looked at first.
  double worst_at(const geom::Vec3& x, double cut = 0) const;
  mutable std::size_t hot = 0;
  /// After a scan of worst_at that looked at every tet (`scanned_full`): each tet's smallest
  /// dihedral angle with v at `scanned_at`, every tet then positively oriented, so these are
  /// min_angle_at's values there.
  mutable std::vector<double> scanned;
  mutable geom::Vec3 scanned_at{};
  mutable bool scanned_full = false;
  /// The smallest dihedral angle of star tet i with v at x (geom::tet_min_dihedral; no
  /// orientation test).
  double min_angle_at(std::size_t i, const geom::Vec3& x) const;
  /// The six dihedral angles of star tet i with v at x (geom::tet_dihedral_angles order).
  std::array<double, 6> angles_at(std::size_t i, const geom::Vec3& x) const;
};

/// Gradients, in degrees per unit length, of the six dihedral angles of the positively
/// oriented tet p (geom::tet_dihedral_angles order) with respect to the position of its vertex
/// s. For edge (i,j) between the faces through k and through l: moving k rotates its face about
/// the edge, d theta / d p_k = n_k / dist(p_k, line ij) with n_k the outward unit normal of the
/// face (i,j,k); likewise for l; the edge's own vertices follow from translation and rotation
/// invariance, d theta / d p_i = -(1 - s_k) d theta / d p_k - (1 - s_l) d theta / d p_l and
/// d theta / d p_j = -s_k d theta / d p_k - s_l d theta / d p_l, where s_k is the parameter of
/// k's foot on the edge (0 at i, 1 at j).
std::array<geom::Vec3, 6> dihedral_gradients(const std::array<const double*, 4>& p, int s);

/// Fill `move` for vertex v with the star `star` (vertex_star). False when v may not move
/// (Fixed, no star, a ghost in the star or a degenerate frame).
bool setup_move(const Context& ctx, VertexId v, const std::vector<TetId>& star, VertexMove& move);

/// Write x as v's coordinates and report the star in `changed`.
void apply_move(Context& ctx, const VertexMove& move, const geom::Vec3& x,
                const std::vector<TetId>& star, std::vector<TetId>& changed);

}  // namespace delmesh::improve_detail
