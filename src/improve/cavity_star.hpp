#pragma once
/// \file
/// The cavity and its star, shared by vertex insertion (vertex_insertion.cpp) and vertex
/// relocation (vertex_relocation.cpp). Not installed.
///
/// Both operations empty a cavity of tets inside one region and fill it with the star of one
/// point over the cavity's boundary: a new vertex for an insertion, an existing interior
/// vertex at a new position for a relocation (whose cavity holds that vertex's whole star).
/// What they share:
///   - the cavity's growth by face neighbours inside the region (grow_cavity);
///   - its boundary as star tets, each a cavity tet with the point in the slot of the vertex
///     opposite the boundary face (cavity_boundary), and the test that the point sees a face;
///   - carving: the tets behind the boundary faces a start point does not see leave the
///     cavity, so the search starts inside the kernel of what is left (carve_cavity);
///   - the star's worst angle at a trial point, as degrees (star_worst, star_worst_from_hot)
///     or as the cheaper signed cos² ranking (star_worst_cos2), with a cut that ends the scan
///     as soon as the point is known to be no better, and "hot" tets that are looked at first;
///   - the compass search over 14 directions (compass_search).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "delmesh/geom/constructions.hpp"
#include "improve/improve_detail.hpp"

namespace delmesh::improve_detail {

/// Compass search: first step as a fraction of the cavity's mean edge length, and the step
/// below which the search stops (as a fraction of the first step).
inline constexpr double kCompassFirstStep = 0.25;
inline constexpr double kCompassLastStep = 1.0 / 256;

/// Whether the (short) list v holds t.
inline bool contains(const std::vector<TetId>& v, TetId t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

/// A cavity and its boundary: each boundary face as (tet, face), whose star tet is the cavity
/// tet with the face's opposite vertex replaced by the point.
struct CavityStar {
  std::vector<TetId> tets;
  std::vector<std::array<VertexId, 4>> star;  ///< slot `apex[i]` is the point's
  std::vector<int> apex;
  std::vector<TetId> owner;  ///< the cavity tet whose face star tet i stands on
  /// Per star tet: its points, nullptr in the point's slot.
  std::vector<std::array<const double*, 4>> points;
  /// Per star tet: the area vector of its face opposite the point as star_worst_cos2
  /// computes it, and 1 / its squared length (the face does not move with the point); filled
  /// by prepare_star before a search with star_worst_cos2.
  struct FixedFace {
    geom::Vec3 n;
    double l2, inv;
  };
  std::vector<FixedFace> fixed;
  /// The star tet that decided the last evaluation (tried first by the next one), and per
  /// direction of the compass search the one that stopped the last trial point that way.
  mutable std::size_t hot = 0;
  mutable std::array<std::uint32_t, 14> direction_hot{};
  /// The star tets by their value at the last fully evaluated point, worst first, and those
  /// values (scratch of star_worst_cos2; the order only speeds up the refusal of points).
  mutable std::vector<std::uint32_t> order;
  mutable std::vector<double> values;
  void sort_order() const;

  /// The points of star tet i with the point at x.
  std::array<const double*, 4> at(std::size_t i, const geom::Vec3& x) const {
    std::array<const double*, 4> p = points[i];
    p[apex[i]] = x.data();
    return p;
  }
};

/// Grow `c` by the neighbours of its tets across faces inside the region of c.tets[0] (not
/// surface faces, not ghosts), up to `max_tets` tets. False when nothing was added.
bool grow_cavity(const Context& ctx, CavityStar& c, std::size_t max_tets);

/// The boundary of the cavity; false when the cavity cannot be replaced by a star: a surface
/// face between two of its tets, a vertex of its tets other than `moving` on no boundary face
/// (it would be left without tets), or `moving` (when not kNone) on a boundary face (the
/// cavity does not hold its whole star). Resets the search state (hot tets, order).
bool cavity_boundary(const Context& ctx, CavityStar& c, VertexId moving = kNone);

/// Whether x sees boundary face i of the cavity from inside: star tet i positively oriented
/// (exact).
bool star_sees(const CavityStar& c, std::size_t i, const geom::Vec3& x);

/// With c's boundary computed (cavity_boundary with the same `moving`): the cavity carved
/// until x sees every boundary face, the tets behind a face x does not see leaving it. True
/// when that is reached; false when the boundary of what is left fails or a tet of `kept`
/// would have to leave. `hidden` is scratch.
bool carve_cavity(const Context& ctx, CavityStar& c, const geom::Vec3& x, VertexId moving,
                  const std::vector<TetId>& kept, std::vector<TetId>& hidden);

/// The distinct vertices of `tets`, sorted, in `out`.
void cavity_vertices(const TetMesh& m, const std::vector<TetId>& tets, std::vector<VertexId>& out);
/// The mean length of the edges of `tets` (each tet's six, shared ones counted again).
double mean_edge(const TetMesh& m, const std::vector<TetId>& tets);

/// An upper bound of the smallest dihedral angle of the star of any point over the cavity's
/// boundary (degrees, up to rounding): at a boundary edge the two star tets on the two
/// boundary faces holding it split the cavity's inner dihedral angle there (the sum of its
/// tets' angles at the edge), so one of them has at most half of it.
/// `angles`, when given, keeps the six dihedral angles of the tets met (tets, angles in
/// step), so the cavities of one search, which share most of their tets, compute each once;
/// it must be cleared when a tet changes.
struct TetAngles {
  std::vector<TetId> tets;
  std::vector<std::array<double, 6>> angles;
  const std::array<double, 6>& of(const TetMesh& m, TetId t);
};
double star_angle_bound(const TetMesh& m, const CavityStar& c, TetAngles* angles = nullptr);

/// Smallest dihedral angle of the star of x over the cavity boundary (0 when a star tet is
/// not positively oriented, exact), and how many star tets are below `target`.
double star_worst(const CavityStar& c, const geom::Vec3& x, double target, std::size_t* below);

/// The same smallest angle, the scan stopping at the first tet at or below `cut` (x is then
/// no better than a point of value `cut`; a value above `cut` is exact), starting at the tet
/// that stopped the last scan and going round.
double star_worst_from_hot(const CavityStar& c, const geom::Vec3& x, double cut = 0);

/// The fixed faces of c's star tets (CavityStar::fixed), for star_worst_cos2.
void prepare_star(CavityStar& c);

/// The worst (largest) signed cos² of a dihedral angle over the star of x (the cosine c as
/// c |c|, monotone in the angle): lower is better, above 1 when a star tet is not positively
/// oriented. The scan stops at the first tet at or above `cut`, so a value at or above `cut`
/// means only that x is no better than a point of that value; a value below it is the exact
/// worst over the star. The tet that stopped the last trial in `direction` (of the compass
/// search) and the tet that stopped the last scan are tried first, then the tets from the
/// worst at the last fully evaluated point down.
double star_worst_cos2(const CavityStar& c, const geom::Vec3& x, double cut = 2,
                       int direction = -1);

/// Compass search from x over 14 directions (the axes and the cube diagonals), step halved
/// when no direction improves, until it falls below kCompassLastStep times the first.
/// `eval(y, value, k)` is the measure of trial point y in direction k (lower is better); it
/// may stop early at `value`, the measure of x, returning anything not below it.
template <class Eval>
void compass_search(double step, geom::Vec3& x, double& value, Eval eval) {
  static constexpr double kDirs[14][3] = {
      {1, 0, 0},  {-1, 0, 0}, {0, 1, 0},   {0, -1, 0}, {0, 0, 1},   {0, 0, -1},  {1, 1, 1},
      {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
  const double last = step * kCompassLastStep;
  while (step > last) {
    bool moved = false;
    for (int k = 0; k < 14; ++k) {
      const double* d = kDirs[k];
      const double s = step / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const geom::Vec3 y{x[0] + s * d[0], x[1] + s * d[1], x[2] + s * d[2]};
      const double v = eval(y, value, k);
      if (v < value) {
        value = v;
        x = y;
        moved = true;
      }
    }
    if (!moved) step *= 0.5;
  }
}

}  // namespace delmesh::improve_detail
