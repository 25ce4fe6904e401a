#pragma once
/// \file
/// The library's one entry point: a boundary description in, a quality tetrahedral mesh out.
///
///     delmesh::Plc plc = delmesh::io::read_plc("part.poly");
///     delmesh::GenerateOptions options;
///     options.radius_edge = 1.414;                 // TetGen's -q1.414
///     delmesh::Mesh mesh = delmesh::generate(plc, options);
///     mesh.write("part.vtu");                      // tets with regions, boundary with markers
///
/// generate() runs the stages in order, each reported through GenerateOptions::progress:
///   check     the input check (check_plc: closed, manifold, planar, no crossing facets);
///             errors throw MeshError (ErrorKind::InvalidInput) with the report
///   surface   the conforming Delaunay surface (Steiner points on segments and in facets)
///   classify  the cells the surface bounds: outside, volume holes, regions
///   fill      the tets of the regions (Bowyer–Watson insert or the advancing front)
///   refine    Delaunay refinement, when a bound is set (radius_edge, max_volume, sizes, size)
///   improve   dihedral-angle improvement after refinement, unless `delaunay`
///   quality   the quality report
///   verify    the conformity check, with `check`
/// A mesh without a bound has the input's and the surface's Steiner points only and is
/// Delaunay; a refined and improved mesh is in general no longer Delaunay
/// (GenerateReport::delaunay says which). Every tet carries its region and every boundary
/// triangle the marker of its input facet. Every error is a delmesh::Error (error.hpp).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/improve/improve.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/mesh/quality.hpp"
#include "delmesh/progress.hpp"
#include "delmesh/refine/refine.hpp"
#include "delmesh/surface/plc.hpp"
#include "delmesh/surface/plc_check.hpp"
#include "delmesh/volume/mesh.hpp"

namespace delmesh {

/// Every option of generate(), with the CLI's names (docs/cli.md) and defaults.
struct GenerateOptions {
  // Quality bounds. Refinement runs when any of radius_edge, max_volume, sizes or size is set;
  // otherwise the mesh has the surface's points only.

  /// Radius-edge ratio bound (`-q`, TetGen's -q). 0: none; else at least 1.1.
  double radius_edge = 0;
  /// Largest tet volume everywhere (`--max-volume`, TetGen's -a). <= 0: none.
  double max_volume = -1;
  /// While refining, also bound each region by its Plc region's max_volume (TetGen's -a with
  /// regional attributes). Regional volumes alone do not start refinement.
  bool region_max_volume = true;
  /// Target edge length per input point (`--size FILE`, TetGen's .mtr), indexed like
  /// Plc::points; empty: none; entries <= 0: no target at that point. Must be empty or hold
  /// one entry per input point (else ErrorKind::InvalidArgument).
  std::vector<double> sizes;
  /// One target edge length everywhere (`--size H`); <= 0: none. Where `sizes` has a target,
  /// that one is used.
  double size = 0;
  /// Sliver-aware refinement (`--sliver-angle`, degrees; 0: off): RefineOptions.
  double sliver_angle = 0;

  // Improvement, after refinement.

  /// Keep the Delaunay property (`--delaunay`): refine, but do not improve.
  bool delaunay = false;
  /// Target smallest dihedral angle of the improvement (`--min-dihedral`, degrees, (0, 70.5]).
  double min_dihedral = 15;
  /// Wall-clock budget of the improvement (`--improve-time`, seconds); negative: none.
  double improve_time = -1;

  // Surface and fill.

  FillMethod fill = FillMethod::Insert;  ///< `--fill insert|front` (the same tets)
  /// Facets within this many degrees of flat form one patch (`--feature-angle`).
  double feature_angle = 0;
  /// Limit on the conforming surface's Steiner points (`--max-steiner`); 0: automatic.
  std::size_t max_steiner_points = 0;
  /// The input check (`--no-check-input` turns off its intersection test).
  PlcCheckOptions input_check;

  /// Run the conformity check after the mesh is made (`--check`); the verdict is in
  /// GenerateReport::checked / verdict (a failed check does not throw).
  bool check = false;
  /// Progress and cancellation (progress.hpp).
  ProgressCallback progress;
};

/// Seconds of one stage.
struct StageTime {
  std::string stage;
  double seconds = 0;
};

/// What generate() did.
struct GenerateReport {
  /// Input counts (of the Plc as given).
  std::size_t input_points = 0, input_facets = 0, input_segments = 0;
  std::size_t region_seeds = 0, holes = 0;
  /// Counts of the check, surface and fill stages (and their seconds).
  MeshStats surface;
  bool refined = false;  ///< refinement ran (`refine` is filled)
  RefineStats refine;
  bool improved = false;  ///< improvement ran (`improve` is filled)
  ImproveStats improve;
  /// The mesh is Delaunay: false once improvement changed it.
  bool delaunay = true;
  QualityReport quality;
  bool checked = false;           ///< the conformity check ran
  CheckResult verdict;            ///< its result (no errors when the mesh is valid or unchecked)
  std::vector<StageTime> stages;  ///< in the order they ran
  PlcCheckReport input_report;    ///< warnings of the input check
  std::vector<std::string> warnings;  ///< e.g. a region seed outside the domain

  double total_seconds() const {
    double t = 0;
    for (const StageTime& s : stages) t += s.seconds;
    return t;
  }
  bool valid() const { return verdict.ok(); }
};

/// A generated mesh: it owns its arrays and the input it was made from.
///
/// Arrays (0-based, contiguous, read-only views valid while the Mesh lives):
///   points()          #V by 3 coordinates: input points first in input order (merged
///                     duplicates skipped), then extra points inside the domain, then Steiner
///                     points (input_vertex() maps input points to vertices)
///   tets()            #T by 4 vertex ids, positively oriented (orient3d > 0)
///   tet_regions()     #T region ids (RegionSummary::id)
///   boundary_faces()  #F by 3 vertex ids: every triangle on an input facet (outer boundary
///                     and interfaces between regions), once, oriented outwards (interfaces:
///                     from the lower region into the higher)
///   face_markers()    #F facet markers of the input facet each triangle lies on
class Mesh {
 public:
  Mesh() = default;

  std::size_t num_vertices() const { return result_.mesh.num_vertices(); }
  std::size_t num_tets() const { return result_.mesh.num_tet_slots(); }
  std::size_t num_boundary_faces() const { return faces_.size(); }

  std::span<const double> points() const { return result_.mesh.coords; }
  std::span<const VertexId> tets() const { return result_.mesh.tet_vertices; }
  std::span<const std::int32_t> tet_regions() const { return result_.mesh.tet_region; }
  std::span<const VertexId> boundary_faces() const { return faces_.tri; }
  std::span<const int> face_markers() const { return faces_.marker; }

  /// One per region, sorted by id: tets, volume, attribute, max volume.
  const std::vector<RegionSummary>& regions() const { return result_.regions; }
  const QualityReport& quality() const { return report_.quality; }
  const GenerateReport& report() const { return report_; }
  /// Per input point its vertex (kNone for an unused point).
  std::span<const VertexId> input_vertex() const { return result_.input_vertex; }

  /// The boundary description the mesh was made from.
  const Plc& input() const { return *input_; }
  /// The mesh storage (adjacency included) and everything the stages keep (surface
  /// triangles with their facets, subsegments, per-face markers), for algorithms that work on
  /// the mesh further.
  const MeshResult& result() const { return result_; }
  const TetMesh& tet_mesh() const { return result_.mesh; }
  const io::BoundaryFaces& faces() const { return faces_; }

  /// The conformity check against input() (check_mesh_conformity: topology, orientation,
  /// facet coverage, markers, region volumes; the Delaunay test while the mesh is Delaunay).
  CheckResult check() const;

  /// Write the mesh; the format from the extension: .vtu (with the boundary triangles),
  /// .msh (Gmsh 4.1, physical groups per region and marker), .mesh (Medit), .node/.ele/.face
  /// (all three). Written atomically. Returns the files written. Throws io::WriteError.
  std::vector<std::string> write(const std::string& path) const;

 private:
  friend Mesh generate(const Plc& plc, const GenerateOptions& options);

  std::shared_ptr<const Plc> input_ = std::make_shared<const Plc>();
  MeshResult result_;
  io::BoundaryFaces faces_;
  GenerateReport report_;
};

/// Mesh `plc` (any Plc as read: duplicates and repeated facets are handled). Throws
/// delmesh::Error: InvalidInput (with input_report()), InvalidArgument (an option out of
/// range), Surface, Empty, Cancelled, Internal.
Mesh generate(const Plc& plc, const GenerateOptions& options = {});

/// Optional region names for reports ("substrate"); "" for none.
using RegionNamer = std::function<std::string(int)>;

/// What a caller adds to report_json(): stages it ran around generate() (reading, writing),
/// the files it wrote, region names.
struct ReportExtras {
  RegionNamer region_name;
  std::vector<StageTime> stages_before;  ///< e.g. {"read", s}
  std::vector<StageTime> stages_after;   ///< e.g. {"write", s}
  std::vector<std::string> outputs;      ///< files written
};

/// The report of `mesh` as the members of one JSON object (without the braces, so a caller
/// can put its own members first): input and stage counts, refinement and improvement
/// statistics, regions with their quality, quality, seconds per stage, peak memory, input
/// warnings, warnings, outputs and, when checked, "valid" — the keys of `delmesh mesh --json`
/// (docs/cli.md).
std::string report_json_members(const Mesh& mesh, const ReportExtras& extras = {});

/// The same as one JSON object.
inline std::string report_json(const Mesh& mesh, const ReportExtras& extras = {}) {
  return "{" + report_json_members(mesh, extras) + "}";
}

/// Peak resident set size of this process so far, bytes (0 where unknown).
std::uint64_t peak_memory_bytes();

}  // namespace delmesh
