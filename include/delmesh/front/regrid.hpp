#pragma once
/// \file
/// Local regridding by the advancing front (Fleischmann & Selberherr: "Locally removing all
/// non-delaunay tetrahedra is simply the reverse process to the growth of tetrahedra. The queue
/// once again holds the front surrounding the gap where tetrahedra have been removed.
/// Reprocessing the queue results in regridding the local region.")
///
/// A cavity is a set of live real tets whose boundary is a closed surface of faces shared with
/// tets outside the set. `regrid` removes the cavity, optionally inserts new points and deletes
/// vertices strictly inside it, and refills it with the advancing front (advance_front.hpp)
/// from the faces of the surrounding tets, linked to them. Refinement (a point added inside the
/// conflict cavity of Bowyer–Watson), vertex removal (the star of the vertex) and moving
/// boundaries use it; when the cavity's boundary faces are Delaunay faces of the new point set,
/// the result is the Delaunay tetrahedralization of that set, tet for tet.

#include <span>
#include <stdexcept>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/front/advance_front.hpp"
#include "delmesh/mesh/tet_mesh.hpp"
#include "delmesh/mesh/traversal.hpp"  // vertex_star: the cavity of a vertex removal

namespace delmesh {

/// Raised for an invalid cavity or point (before the mesh is changed), or when the refill
/// leaves a given point unused (after rolling back).
class RegridError : public Error {
 public:
  explicit RegridError(const std::string& what) : Error(ErrorKind::InvalidArgument, what) {}
};

struct RegridResult {
  std::vector<TetId> tets;         ///< the new tets
  std::vector<VertexId> inserted;  ///< vertex ids of the inserted points, in input order
  FrontStats stats;
};

/// Remove the tets `cavity`, insert the points `insert_xyz` (3 doubles each; each must lie
/// strictly inside the cavity and differ from every vertex), delete the vertices `remove`
/// (each must be a vertex of the cavity not on its boundary; it stays in `mesh.coords` with no
/// tet and a kNone hint), and refill the cavity with Delaunay tetrahedra by the advancing
/// front. Inserted points become vertices num_vertices(), num_vertices()+1, ... in order.
/// When all cavity tets carry one region tag the new tets get it.
///
/// Strong guarantee: on any exception (RegridError, FrontError) the mesh is as before, except
/// for the order of its free list.
RegridResult regrid(TetMesh& mesh, std::span<const TetId> cavity,
                    std::span<const double> insert_xyz = {}, std::span<const VertexId> remove = {},
                    const FrontOptions& options = {});

}  // namespace delmesh
