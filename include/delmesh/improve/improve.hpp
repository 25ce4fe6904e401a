#pragma once
/// \file
/// Mesh improvement (DESIGN.md §10): raise the worst dihedral angles of a boundary-conforming
/// mesh without changing its boundary or its regions. Runs after refinement.
///
/// Operations (one file each in src/improve/): 2-3, 3-2 and 4-4 flips; edge removal (the ring
/// of tets around an edge replaced by the best triangulation of the ring polygon, as HXT's);
/// multi-face removal; smoothing of a vertex to maximise the smallest dihedral angle of its
/// star (not Laplace); random perturbation of a sliver's vertex; insertion of a new interior
/// vertex in a small cavity around a tet nothing else mends (Klingner & Shewchuk 2007). A pass
/// serves a queue of the tets whose smallest dihedral angle is below the target, worst first,
/// trying the operations in order and accepting only a change that raises the worst angle of the
/// tets it replaces; passes repeat until the target is met, a pass gains nothing, or the time
/// budget is spent. Then compound operations (a new vertex inserted even where its star alone is no
/// better, followed by local passes; undone unless the mesh gains) try the tets still below the
/// target.
///
/// Invariants (tests/improve/ check them on every input): no tet inverted (exact orient3d);
/// every surface triangle stays a face, with its marker (topological operations never touch a
/// surface face; smoothed surface vertices move within their facet's plane or along their
/// subsegment; input vertices never move); region tags and region volumes do not change; the
/// worst dihedral angle never gets worse. The mesh is in general no longer Delaunay afterwards
/// (users who need the Delaunay property skip this step: `delmesh mesh --delaunay`).
#include <array>
#include <cstddef>
#include <functional>

#include "delmesh/volume/mesh.hpp"

namespace delmesh {

struct ImproveOptions {
  /// Target smallest dihedral angle, degrees (`--min-dihedral`). Tets below it are queued.
  double min_dihedral_degrees = 15;
  /// Wall-clock budget in seconds (`--improve-time`); negative: none. Checked between
  /// operations, so the run ends within one operation of the budget.
  double time_budget_seconds = -1;
  /// Upper bound on passes (a pass serves the whole queue once).
  int max_passes = 20;
  /// Operation switches (all on by default; the tests use them to isolate one operation).
  bool flips = true;
  bool edge_removal = true;
  bool multi_face_removal = true;
  bool smoothing = true;
  bool perturbation = true;
  /// Insertion of a new interior vertex where nothing else helps (vertex_insertion.cpp).
  bool vertex_insertion = true;
  /// Compound operations once the passes stop: a new vertex inserted even where its star alone
  /// is no better, then passes over the bad tets, all undone unless the mesh gains (needs
  /// vertex_insertion).
  bool compound = true;
  /// Seed of the perturbation's random directions (results are reproducible for one seed).
  unsigned seed = 1;
  /// Called after each pass: (pass, tets below the target, worst angle in degrees).
  std::function<void(int, std::size_t, double)> progress;
};

struct ImproveStats {
  /// Smallest dihedral angle over all tets, degrees, before and after.
  double min_dihedral_before = 0, min_dihedral_after = 0;
  /// Tets below 5, 10, 15 degrees (QualityReport::kLowAngleThresholds) before and after.
  std::array<std::size_t, 3> below_before{}, below_after{};
  /// Tets below the target before and after.
  std::size_t bad_before = 0, bad_after = 0;
  // accepted operations
  std::size_t flips23 = 0, flips32 = 0, flips44 = 0;
  std::size_t edge_removals = 0, multi_face_removals = 0;
  std::size_t smoothed = 0, perturbed = 0;
  std::size_t inserted = 0;  ///< new interior vertices
  std::size_t compound = 0;  ///< compound operations kept (each counted in `inserted` too)
  /// of them, those that began with a relocation of an interior vertex (not in `inserted`)
  std::size_t relocated = 0;
  int passes = 0;
  bool time_budget_reached = false;
  std::size_t tets_before = 0, tets_after = 0;
  double seconds = 0;
};

/// Improve `result` in place: mesh (tets, vertex coordinates of non-input vertices, new
/// interior vertices appended),
/// face_marker, tet_region; surface_triangles / surface_facet / segments keep their vertex
/// ids (their coordinates may move within their facet or segment); regions[i].tets and
/// .volume, stats.tets are recomputed. Throws std::invalid_argument for a target outside
/// (0, 70.5] degrees.
ImproveStats improve(MeshResult& result, const ImproveOptions& options = {});

}  // namespace delmesh
