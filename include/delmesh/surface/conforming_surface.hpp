#pragma once
/// \file
/// Conforming Delaunay surface (DESIGN.md §7): the surface triangulation of a PLC, refined with
/// Steiner points on the input surface until every surface triangle (and every input segment)
/// is a face (edge) of the Delaunay tetrahedralization of all points.
///
/// Input: a Plc whose exact duplicate vertices are merged (merge_duplicate_vertices), whose
/// repeated facets are removed (remove_duplicate_facets) and which passed check_plc without
/// errors. The caller (the `mesh()` pipeline of the volume layer) does those steps.
///
/// Edge classes. A surface edge is a *feature* edge, kept whatever happens, when it lies on an
/// input segment, on a loop edge of a facet that has several polygons or hole points, on an
/// edge of more than two facets (triple lines of interfaces), on an edge whose two facets carry
/// different markers, or between two facets that are not coplanar: with
/// `feature_angle_degrees == 0` coplanar means exactly coplanar (exact orient3d == 0); with a
/// positive angle, facets whose normals differ by at most that angle count as flat. All other
/// edges are *flippable*: facets joined across flippable edges form one planar (or near-flat)
/// patch, triangulated together, so its inner edges are free to flip.
///
/// Method: every patch is triangulated in its plane (2D constrained Delaunay, holes
/// respected). Then, in rounds: the Delaunay tetrahedralization of all points is computed with
/// the kernel (delaunay.hpp); every surface triangle and subsegment missing from it is found;
/// where flipping a flippable edge gives triangles that are faces of the tetrahedralization the
/// edge is flipped (this resolves cospherical ties the same way the kernel's SoS does);
/// otherwise a missing or encroached subsegment is split (at its midpoint, or at a power-of-two
/// distance from a vertex shared with another feature edge at a small angle: concentric
/// shells, so splitting terminates), and a missing triangle whose edges are present gets its
/// circumcenter (in its plane) inserted into its patch, unless that point encroaches a
/// subsegment of the patch, which is split instead. Rounds stop when nothing is missing.
/// Before each round a local floating-point pass (no tetrahedralization) splits what cannot be
/// a Delaunay face (no sphere through the triangle is empty of nearby points), so that on the
/// inputs measured in docs/surface.md the first round already finds nothing missing. Tilted
/// patches are triangulated in an orthonormal frame of their plane (dropping a coordinate
/// would not preserve circles, so its 2D Delaunay triangles would not be Delaunay in 3D).
///
/// Steiner points lie on the input surface up to rounding: a segment's midpoint is the rounded
/// (a+b)/2, a facet point the rounded circumcenter. So with `feature_angle_degrees == 0` the
/// output surface is the input surface up to rounding of the Steiner points (exact for
/// axis-aligned facets); `max_deviation` reports the largest distance of a Steiner point from
/// its facet's plane.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/error.hpp"
#include "delmesh/surface/plc.hpp"

namespace delmesh {

struct ConformingOptions {
  /// Facets meeting within this angle (degrees) of flat may share flippable edges. 0: only
  /// exactly coplanar facets with equal markers.
  double feature_angle_degrees = 0;
  /// Safety limit on the number of surface Steiner points (ConformingError when exceeded);
  /// 0: automatic, max(20000, 20 x (points + facets)), enough for real inputs and reached
  /// within seconds where splitting cannot end (surfaces closer than rounding).
  std::size_t max_steiner_points = 0;
  /// Called now and then: (stage, done, total). Stages: "triangulate", "conform".
  std::function<void(const char*, std::size_t, std::size_t)> progress;
};

/// Where a point of the conforming surface comes from.
enum class SurfacePointKind : std::uint8_t {
  Input,    ///< a point of the Plc (index < num_input_points)
  Extra,    ///< one of Plc::extra_points (TetGen's -i), kept as a mesh vertex
  Segment,  ///< a Steiner point on a feature edge (subsegment split)
  Facet,    ///< a Steiner point inside a patch
};

struct ConformingStats {
  std::size_t rounds = 0;          ///< Delaunay rounds (the last one finds nothing missing)
  std::size_t segment_splits = 0;  ///< Steiner points on feature edges
  std::size_t facet_splits = 0;    ///< Steiner points inside patches
  std::size_t flips = 0;           ///< flippable edges flipped to match the tetrahedralization
  std::size_t patches = 0;         ///< planar patches triangulated
  std::size_t feature_edges = 0;   ///< feature edges of the input (before splitting)
  double max_deviation = 0;        ///< largest distance of a Steiner point from its plane
  double triangulate_seconds = 0;
  double delaunay_seconds = 0;  ///< all Delaunay rounds
  double conform_seconds = 0;   ///< everything else in the rounds
};

struct ConformingSurface {
  /// Points: the Plc's points in order (index = Plc index), then its extra points, then the
  /// Steiner points. 3 doubles each.
  std::vector<double> points;
  std::vector<SurfacePointKind> point_kind;  ///< one per point
  std::size_t num_input_points = 0;
  /// Extra points kept: an extra point equal to an input point or to an earlier extra point is
  /// not repeated in `points` (the kernel would drop it as a duplicate).
  std::size_t num_extra_points = 0;
  /// One per Plc::extra_points entry: its index in `points` (for a dropped duplicate, the index
  /// of the point it repeats).
  std::vector<std::uint32_t> extra_vertex;
  /// Surface triangles, 3 point indices each, oriented like their facet: (b-a)x(c-a) points
  /// along the facet's reference normal (facet_triangulation.hpp). Every triangle is a face of
  /// `delaunay.mesh`; no triangle appears twice.
  std::vector<std::uint32_t> triangles;
  std::vector<std::uint32_t> triangle_facet;  ///< Plc facet index per triangle
  /// Per triangle, the face 4t+f of `delaunay.mesh` it lies on, seen from the real (non-ghost)
  /// tet of smaller id on its two sides (the exact rounds find it when they check the face).
  std::vector<std::uint32_t> triangle_face;
  /// Feature edges after splitting (2 point indices each, smaller first, sorted): every one is
  /// an edge of `delaunay.mesh`. Includes the pieces of Plc::segments not on any facet.
  std::vector<std::uint32_t> segments;
  /// The Delaunay tetrahedralization of `points` (vertex i = point i) in which every surface
  /// triangle and segment is present; the volume layer classifies or regrows it.
  DelaunayResult delaunay;
  ConformingStats stats;
};

/// Raised when the surface cannot be made conforming: a patch cannot be triangulated (the
/// message names the facet), or the Steiner limit is reached (the message names the place
/// where splitting concentrated).
class ConformingError : public Error {
 public:
  explicit ConformingError(const std::string& what) : Error(ErrorKind::Surface, what) {}
};

/// The conforming Delaunay surface of `plc` (see the file comment for the preconditions).
ConformingSurface conforming_surface(const Plc& plc, const ConformingOptions& options = {});

}  // namespace delmesh
