#pragma once
/// \file
/// Validity checker of a Mesh2D against its input, with exact predicates (used by every test
/// that makes a 2D mesh, and by `delmesh triangulate --check`).

#include <string>
#include <vector>

#include "delmesh/mesh2d/pslg.hpp"
#include "delmesh/mesh2d/triangulate.hpp"

namespace delmesh::mesh2d {

struct Check2DOptions {
  /// Also require every edge, segments included, to be locally Delaunay (Triangle -D).
  bool conforming_delaunay = false;
  /// Skip the constrained Delaunay test (meshes changed after triangulation).
  bool delaunay = true;
};

struct Check2DResult {
  bool ok = true;
  std::vector<std::string> problems;   ///< the first few, one line each
  std::size_t inverted = 0;            ///< triangles with orient2d <= 0
  std::size_t bad_adjacency = 0;       ///< neighbour arrays not symmetric, non-manifold edges
  std::size_t non_delaunay = 0;        ///< edges not locally (constrained) Delaunay
  std::size_t open_boundary = 0;       ///< boundary edges that are not segments
  std::size_t uncovered_segments = 0;  ///< input segments not covered by output subsegments
  double area = 0;                     ///< sum of triangle areas
  double boundary_area = 0;            ///< shoelace over the mesh's boundary edges
  std::vector<double> region_area;     ///< per Pslg region (index), plus [regions] for none
};

/// Orientation (exact), adjacency symmetry, constrained Delaunay (exact incircle; segments are
/// exempt unless conforming), boundary edges all on segments, every input segment covered by
/// a chain of collinear subsegments, and the area by triangles equal to the area enclosed by
/// the boundary (shoelace) within rounding.
Check2DResult check_mesh2d(const Mesh2D& mesh, const Pslg& pslg,
                           const Check2DOptions& options = {});

}  // namespace delmesh::mesh2d
