#pragma once
/// \file
/// Delaunay refinement of a boundary-conforming mesh (DESIGN.md §9): bad tetrahedra are split
/// by inserting their circumcentres, unless a circumcentre encroaches a subsegment or subfacet,
/// which is split instead (subsegments before subfacets before tets; Ruppert 1995, Shewchuk
/// 1998/2002, Si 2015). The mesh stays Delaunay and boundary conforming; regions and facet
/// markers are kept.
///
/// A tet is bad when its radius-edge ratio exceeds `radius_edge_bound`, its volume exceeds
/// the maximum volume (global, or its region's), or its longest edge the target size, in a
/// priority queue worst first. Insertion: the tet that contains the circumcentre (the bad tet
/// or, as Fleischmann & Selberherr say, a neighbour of it) starts the Bowyer–Watson cavity,
/// which for a circumcentre never crosses a surface face; the hole is retriangulated as the
/// star of the new point. Refinement works on the Delaunay tetrahedralization of all vertices
/// (outside tets kept until the end); a point inserted on a facet or subsegment may remove
/// faces of other facets, which are then split until they are faces again (docs/refine.md).
/// Small input angles are protected so refinement terminates on every input; tets left bad are
/// counted and reported.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "delmesh/volume/mesh.hpp"

namespace delmesh {

struct RefineOptions {
  /// Radius-edge ratio bound (TetGen's -q). 0 disables the ratio criterion. Values below about
  /// 1.1 may not terminate and are rejected (std::invalid_argument).
  double radius_edge_bound = 2.0;
  /// Global maximum tet volume (TetGen's -a); negative for none.
  double max_volume = -1;
  /// Also apply each region's RegionSummary::max_volume (from the .poly region list).
  bool region_max_volume = true;
  /// Target edge length per mesh vertex at the start (TetGen's -m with a .mtr file; the CLI's
  /// `--size FILE` gives one per input point): a tet is bad when its longest edge exceeds the
  /// mean target of its vertices. Empty: no sizing; entries <= 0 mean no target at that vertex.
  /// New vertices interpolate the targets of the element they split (inverse distance).
  std::vector<double> vertex_size;
  /// Sliver-aware refinement (degrees; 0: off): once no tet is bad, tets whose smallest
  /// dihedral angle is below this are split too, worst first, but only where the circumcentre
  /// goes in as it is (it encroaches no subsegment or subfacet, its cavity crosses no surface
  /// face, it clears the size floor) — so it never forces splits elsewhere — and at most as
  /// many points as the mesh has when this phase begins (termination stays guaranteed).
  double sliver_dihedral_degrees = 0;
  /// Safety limit on inserted points (all kinds together); refinement stops there and the
  /// remaining bad tets are reported.
  std::size_t max_steiner_points = 10'000'000;
  /// Called now and then with (points inserted, bad tets queued).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// A tet left above the bound, and why.
struct RemainingBadTet {
  std::array<VertexId, 4> vertices{};
  double radius_edge = 0;
  /// What stopped its split (e.g. "small input angle at vertex 12 (3.2 degrees)").
  std::string reason;
};

struct RefineStats {
  std::size_t volume_points = 0;   ///< circumcentres of tets inserted
  std::size_t facet_points = 0;    ///< subfacet splits
  std::size_t segment_points = 0;  ///< subsegment splits
  std::size_t rejected = 0;        ///< circumcentres rejected for encroachment
  std::size_t sliver_points = 0;   ///< of volume_points, circumcentres of slivers
  std::size_t tets_before = 0, tets_after = 0;
  std::size_t remaining_bad = 0;           ///< tets still above a bound at the end
  std::vector<RemainingBadTet> remaining;  ///< the first of them, with reasons
  bool steiner_limit_reached = false;
  /// Subfacets and subsegments removed from the tetrahedralization by a point inserted on
  /// another facet or subsegment, and recovered by splitting them.
  std::size_t lost_subfacets = 0, lost_subsegments = 0;
  /// Cells of tets made while the surface was incomplete whose region the flood fill read
  /// ambiguously (0 unless something is wrong; the majority was taken).
  std::size_t label_conflicts = 0;
  /// Cavities of surface points could cross other facets (the outside tets were present).
  bool crossing = false;
  /// The full tetrahedralization was MeshResult::full_triangulation (not computed again).
  bool handed_over = false;
  /// A lost subfacet could not be recovered and refinement started over in the conservative
  /// mode (no cavity crosses another facet); lost_before_restart counts the first run's losses.
  bool restarted = false;
  std::size_t lost_before_restart = 0;
  /// Why the first run gave up (empty unless restarted).
  std::string restart_reason;
  double seconds = 0;
};

/// Refine `result` in place (mesh, face_marker, surface_triangles, surface_facet, segments,
/// regions' counts and volumes, stats.vertices / stats.tets).
RefineStats refine(MeshResult& result, const RefineOptions& options = {});

}  // namespace delmesh
