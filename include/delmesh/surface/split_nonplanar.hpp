#pragma once
/// \file
/// Splitting polygon facets that are not exactly planar into triangles of their own vertices.
///
/// CAD exports write quads and other polygons whose vertices are planar only to about 1e-6 of
/// their size. check_plc refuses them beyond its planarity tolerance, and within it the surface
/// triangulates them in a plane they do not exactly lie in, so the mesh no longer honours the
/// input exactly (the conformity check then fails on the region volumes). A triangle is always
/// planar: replacing such a polygon by triangles of its vertices (no new points) gives the input
/// surface exactly, with the polygon's diagonals as new edges.

#include <cstddef>
#include <vector>

#include "delmesh/surface/plc.hpp"

namespace delmesh {

struct SplitNonplanarReport {
  std::size_t polygons_split = 0;    ///< facets replaced by triangles
  std::size_t triangles_added = 0;   ///< facets appended (each split polygon of n vertices: n-3)
  std::size_t not_triangulable = 0;  ///< non-planar polygons left as they were (see below)
  /// For each facet appended by the split, the facet it was split from: facet
  /// plc.num_facets() - triangles_added + i comes from source_facet[i].
  std::vector<std::size_t> source_facet;
};

/// Replaces each facet made of one polygon of 4 or more vertices, without facet holes, whose
/// vertices are not exactly coplanar (exact orient3d against the polygon's best-fit reference
/// triangle), by triangles of its vertices with the facet's marker: the first keeps the facet's
/// index (so indices the caller knows stay valid), the others are appended after every facet.
/// The triangulation is chosen in the polygon's best-fit plane (Newell's normal): for a quad the
/// diagonal whose two triangles have the larger smallest angle, among those whose triangles
/// keep the polygon's orientation; for more vertices, ear clipping taking the ear with the
/// largest smallest angle each time. Each triangle keeps the polygon's orientation, so an
/// outward-oriented surface stays outward. A polygon whose projection overlaps itself has no
/// such triangulation, and one with a vertex farther than 1e-2 of its size from the best-fit
/// plane has no plane to triangulate in: both are left as they were (counted in
/// not_triangulable; check_plc reports them).
/// Facets with several polygons or with holes (TetGen .poly/.smesh) are left alone.
SplitNonplanarReport split_nonplanar_polygons(Plc& plc);

}  // namespace delmesh
