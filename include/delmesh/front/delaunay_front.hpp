#pragma once
/// \file
/// Delaunay tetrahedralization of a point set by the advancing front (DESIGN.md §6), the
/// alternative to Bowyer–Watson insertion behind `delmesh delaunay --algorithm front`.
///
/// The convex hull comes from the kernel (`delaunay()`); its ghost tets are kept and their
/// faces towards the hull's interior (face 3 of each ghost) are the initial front. The interior
/// is then grown by the advancing front. Both use the same perturbed predicates, so the result
/// equals the kernel's, tet for tet (as vertex sets; slot order differs).

#include <span>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/front/advance_front.hpp"
#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

/// Delete every real tet of a point-set triangulation closed by ghost tets and rebuild the
/// interior with the advancing front from the ghosts' faces. Candidates are the points with
/// duplicate_of[i] == i (all points when `duplicate_of` is empty). Vertex hints are reset.
FrontStats refill_interior(TetMesh& mesh, std::span<const VertexId> duplicate_of,
                           const FrontOptions& options = {});

/// `delaunay(xyz, delaunay_options)` for the hull, then `refill_interior`. Same result form as
/// `delaunay()`: vertex i = point i, real tets plus ghost tets, duplicates reported. When
/// `stats` is given it receives the front's statistics. Throws DegenerateInputError like
/// `delaunay()`, FrontError if the fill fails (which would be a bug).
DelaunayResult delaunay_front(std::span<const double> xyz,
                              const DelaunayOptions& delaunay_options = {},
                              const FrontOptions& front_options = {}, FrontStats* stats = nullptr);

}  // namespace delmesh
