#pragma once
/// \file
/// Delaunay refinement of a constrained Delaunay triangulation (refine2d.cpp): Ruppert's
/// algorithm (1995) with Chew's and Shewchuk's refinements as Triangle implements them
/// (Shewchuk 2002, "Delaunay refinement algorithms for triangular mesh generation"):
///   - encroached subsegments first (diametral lens for quality meshes, circle for -D),
///     split at the midpoint or, next to an input vertex where segments meet, on concentric
///     shells of power-of-two radii so that small input angles do not cascade;
///   - then bad triangles, worst first, at Üngör's off-centre (2004) or the circumcentre; a
///     point that would encroach a subsegment is withdrawn and the subsegment split instead;
///   - a skinny triangle whose shortest edge joins two segment vertices equidistant from the
///     input vertex their segments share is left alone: it sits in a small input angle and
///     splitting it would never end (Shewchuk 2002, §5; Miller, Pav & Walkington 2003).

#include <cstddef>
#include <vector>

#include "delmesh/mesh2d/triangulate.hpp"
#include "mesh2d/triangulation.hpp"

namespace delmesh::mesh2d::detail {

struct RefineSetup {
  const Options2D* options = nullptr;
  /// Per segment id: its two input endpoints (kNone for the convex hull's id).
  std::vector<Index> segment_ends;
  /// Per vertex: an input vertex where two or more segments meet.
  std::vector<char> joint;
  /// Per triangle tag (region slot): area bound, <= 0 for none.
  std::vector<double> region_max_area;
  /// Per vertex target edge length (may be empty).
  std::vector<double> vertex_size;
  /// Length below which no edge is split (relative to the bounding box).
  double min_length = 0;
  /// Set by refine(): the Steiner budget ran out.
  bool steiner_limit_hit = false;
};

/// Refines `tr` in place (tags >= 0 are the domain). Counts go into `report`.
void refine(Triangulation& tr, RefineSetup& setup, Report2D& report);

/// Triangle's small-angle rule for domain triangle t (see above).
bool in_small_input_angle(const Triangulation& tr, const RefineSetup& setup, Index t);

/// Smallest angle of triangle t in degrees.
double min_angle_degrees(const Triangulation& tr, Index t);

}  // namespace delmesh::mesh2d::detail
