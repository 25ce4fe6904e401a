#pragma once
/// \file
/// The meshing pipeline (DESIGN.md §1, §7, §8): a PLC in, a boundary-conforming Delaunay
/// tetrahedral mesh of its regions out, every tet tagged with its region and every surface face
/// with its facet marker.
///
/// Stages (each reported through MeshOptions::progress):
///   1. "check"     check_plc on the Plc as given, so the report names the caller's indices
///                  (errors throw MeshError with the report; warnings are kept in the result),
///                  then merge exact duplicate vertices and drop repeated facets;
///   2. "surface"   the conforming Delaunay surface (surface/conforming_surface.hpp), which also
///                  yields the Delaunay tetrahedralization of all points;
///   3. "classify"  the cells of space bounded by the surface, found by flood fill over the
///                  tetrahedralization without crossing surface faces; the cell touching the
///                  convex hull is outside, cells containing a volume hole point are removed,
///                  every other cell is a region (see below);
///   4. "fill"      --fill insert: keep the classified tets of the tetrahedralization;
///                  --fill front: build the tets of the regions again, from nothing, with the
///                  advancing front (front/advance_front.hpp) started from the surface triangles
///                  oriented into the regions (both orientations on interfaces). Both fills
///                  give the same tets (the front's candidates are compared with the same SoS
///                  insphere as the kernel's).
///
/// Regions. With Plc::regions, the cell containing a region's seed point gets its id
/// (PlcRegion::id); a seed outside the domain or in a hole is reported as a warning and
/// ignored; a cell with no seed gets id 0 (TetGen's attribute for unmarked regions). Without
/// Plc::regions, the cells are numbered 1, 2, ... in the order of the smallest facet index on
/// their boundary (two cells sharing that facet: the one behind it, i.e. the side its normal
/// points away from, first), so shells read from several STL solids or Medit refs keep their
/// input order. A seed or hole point exactly on the surface goes to the cell of the tet with
/// the lexicographically smallest sorted vertex quadruple among the tets holding it whose cell
/// is acceptable (a region for a seed, not the outside for a hole), with a warning for a seed
/// (docs/volume.md).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/mesh/tet_mesh.hpp"
#include "delmesh/surface/plc.hpp"
#include "delmesh/surface/plc_check.hpp"

namespace delmesh {

/// face_marker entry of a face that does not lie on the input surface.
inline constexpr int kNoFaceMarker = INT32_MIN;
/// tet_region of the tets of MeshResult::full_triangulation outside the regions (outside the
/// surface, in a volume hole, and the ghosts).
inline constexpr std::int32_t kOutsideRegionTag = INT32_MIN;

enum class FillMethod { Insert, Front };

struct MeshOptions {
  FillMethod fill = FillMethod::Insert;
  /// See ConformingOptions::feature_angle_degrees.
  double feature_angle_degrees = 0;
  /// Options of the input check (planarity tolerance, ...).
  PlcCheckOptions plc_check;
  /// Safety limit on the number of surface Steiner points (ConformingError when exceeded);
  /// 0: automatic, max(20000, 20 x (points + facets)), enough for real inputs and reached
  /// within seconds where splitting cannot end (surfaces closer than rounding).
  std::size_t max_steiner_points = 0;
  /// Keep the Delaunay tetrahedralization of all mesh vertices in
  /// MeshResult::full_triangulation, so refine() starts from it instead of computing it again.
  /// Only the insert fill has it, and only when every point of the conforming surface is a mesh
  /// vertex (no point outside the regions, no duplicate); otherwise the field stays empty.
  bool keep_full_triangulation = false;
  /// Called at the start of each stage and now and then inside long ones: (stage, done,
  /// total); total 0 when unknown. "surface" reports (Steiner points so far, Delaunay round)
  /// on every round, local pass and batch of facet triangulations; "fill" reports (tets, 0)
  /// once more when the tets are made (the fill itself reports nothing in between).
  std::function<void(const char*, std::size_t, std::size_t)> progress;
};

struct RegionSummary {
  int id = 0;            ///< the tag stored in TetMesh::tet_region
  double attribute = 0;  ///< the PlcRegion attribute (id when there was none)
  std::size_t tets = 0;
  double volume = 0;       ///< sum of tet volumes
  double max_volume = -1;  ///< PlcRegion::max_volume, or -1
};

struct MeshStats {
  std::size_t input_points = 0;       ///< points of the Plc as given
  std::size_t merged_duplicates = 0;  ///< exact duplicate points merged
  std::size_t removed_facets = 0;     ///< repeated facets dropped
  std::size_t extra_points = 0;       ///< Plc::extra_points given
  std::size_t extra_points_used = 0;  ///< of those, inside the domain (mesh vertices)
  std::size_t segment_steiner = 0;    ///< Steiner points on feature edges
  std::size_t facet_steiner = 0;      ///< Steiner points inside facets
  std::size_t surface_triangles = 0;  ///< triangles of the conforming surface
  std::size_t delaunay_rounds = 0;    ///< rounds of the conforming surface
  std::size_t vertices = 0;           ///< vertices of the mesh
  std::size_t tets = 0;               ///< tets of the mesh
  double max_surface_deviation = 0;   ///< ConformingStats::max_deviation
  double check_seconds = 0;
  double surface_seconds = 0;
  double classify_seconds = 0;
  double fill_seconds = 0;
  double total_seconds = 0;
};

struct MeshResult {
  /// The tets of the regions only: no ghosts, no outside or hole tets, compacted (no free
  /// slots); faces on the outer boundary and around holes have adjacency kNone. tet_region is
  /// filled. Vertices: the used points of the conforming surface, input points first in input
  /// order (merged duplicates skipped), then used extra points, then Steiner points.
  TetMesh mesh;
  /// 4 per tet slot: the facet marker of face 4t+f when it lies on a surface triangle, else
  /// kNoFaceMarker. Pass to io::boundary_faces.
  std::vector<int> face_marker;
  /// Empty unless MeshOptions::keep_full_triangulation (see there): the Delaunay
  /// tetrahedralization of the vertices of `mesh` (same coordinates, same numbering) closed by
  /// ghost tets, compacted; tet_region is a domain tet's region and kOutsideRegionTag for the
  /// others (ghosts included). Its domain tets are the tets of `mesh`, in the same order and
  /// with their vertices in the same order. refine() takes it (and leaves it empty).
  TetMesh full_triangulation;
  /// The surface triangles that bound a region (3 mesh vertex ids each, oriented like their
  /// facet) and the facet index of each in the Plc passed to mesh().
  std::vector<std::uint32_t> surface_triangles;
  std::vector<std::uint32_t> surface_facet;
  /// The feature subsegments of the conforming surface (ConformingSurface::segments) with both
  /// ends in the mesh: 2 mesh vertex ids each, smaller first. Every one is a mesh edge.
  std::vector<std::uint32_t> segments;
  /// One per input point: its mesh vertex (merged duplicates map to the kept copy), or kNone
  /// when the point is in no tet (an unused extra point never is; see extra_vertex).
  std::vector<VertexId> input_vertex;
  /// One per Plc extra point: its mesh vertex, or kNone when it lies outside the domain.
  std::vector<VertexId> extra_vertex;
  std::vector<RegionSummary> regions;  ///< sorted by id
  PlcCheckReport input_report;         ///< warnings of the input check
  std::vector<std::string> warnings;   ///< e.g. a region seed outside the domain
  MeshStats stats;
};

/// Thrown by mesh(). kind() is ErrorKind::InvalidInput (the Plc has errors: report() lists
/// them), Surface (the conforming surface failed: ConformingError's message), Internal (the
/// front fill failed: FrontError's message; a bug if the surface is valid) or Empty (no
/// region: every cell is outside or a hole).
class MeshError : public Error {
 public:
  using Kind = ErrorKind;
  MeshError(Kind kind, const std::string& what, PlcCheckReport report = {})
      : Error(kind, what), report_(std::move(report)) {}
  const PlcCheckReport& report() const { return report_; }
  const PlcCheckReport* input_report() const noexcept override {
    return kind() == ErrorKind::InvalidInput ? &report_ : nullptr;
  }

 private:
  PlcCheckReport report_;
};

/// Mesh `plc` (any Plc as read: duplicates and repeated facets are handled here).
MeshResult mesh(const Plc& plc, const MeshOptions& options = {});

}  // namespace delmesh
