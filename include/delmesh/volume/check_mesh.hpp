#pragma once
/// \file
/// The checker's conformity part (DESIGN.md §12): a MeshResult against the Plc it was made from.

#include "delmesh/mesh/check.hpp"
#include "delmesh/surface/plc.hpp"
#include "delmesh/volume/mesh.hpp"

namespace delmesh {

struct ConformityCheckOptions {
  /// Relative tolerance of the region volume comparison.
  double volume_tolerance = 1e-9;
  /// Also run check(mesh, CheckLevel::Delaunay) (local Delaunay across every interior face).
  bool check_delaunay = true;
};

/// Checks, with error keys:
///   - everything of check(result.mesh, Delaunay) (when check_delaunay);
///   - "surface face:"  every surface triangle is a face of the mesh, with the marker of its
///     facet in face_marker on every tet side it has; no face carries a marker unless it lies on
///     a surface triangle;
///   - "interface:"     two tets of different regions meet only across surface triangles; a
///     face with no neighbour (kNone) is a surface triangle;
///   - "facet coverage:" every input facet (each polygon triangulated independently, holes
///     removed) is exactly covered by the surface triangles of that facet: the triangles lie in
///     the facet (every vertex within rounding of its plane, centroid inside the facet's
///     triangulation) and their areas sum to the facet's area (relative 1e-9);
///   - "region volume:"  for every region, the sum of its tet volumes equals the volume the input
///     facets enclose for it, computed from the input polygons alone by the divergence theorem
///     (each facet's contribution counted for the regions on its two sides, read off the mesh),
///     to `volume_tolerance`; and the regions' total equals the total enclosed volume.
CheckResult check_mesh_conformity(const MeshResult& result, const Plc& plc,
                                  const ConformityCheckOptions& options = {});

}  // namespace delmesh
