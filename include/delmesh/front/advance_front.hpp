#pragma once
/// \file
/// Advancing-front Delaunay tetrahedralization of a region bounded by an oriented front of
/// triangles (DESIGN.md §6; Fleischmann & Selberherr, "A New Approach to Fully Unstructured
/// Three-dimensional Delaunay Mesh Generation with Improved Element Quality").
///
/// The point set is fixed. The front faces are queued; for a front face the Delaunay fourth
/// point is searched with a point-bucket octree, the tetrahedron is attached, and each of its
/// other three faces either closes against a front face (the fronts merge) or joins the front.
/// The fill stops when the queue is empty. Only Delaunay tetrahedra are made, and candidates
/// are compared with the same perturbed insphere (`geom::insphere_sos`, vertex ids as indices)
/// the Bowyer–Watson kernel uses, so on the same region both give the same tetrahedra.
///
/// Front face convention. A front face is a face handle F = 4t+f of a tet t *outside* the
/// region to fill (a ghost tet, a tet around a cavity, or a tet the front built); the face must
/// be open, `mesh.adjacent(t,f) == kNone`. Its vertices in `kFaceVertex[f]` order, (a,b,c),
/// have the right-hand normal (b-a)x(c-a) pointing out of t, i.e. into the region:
///
///               p                the tet built on F is (a,b,c,p) with
///              /|\                 orient3d(a,b,c,p) > 0 (positively oriented, tet_mesh.hpp),
///             / | \ region         and its face 3 = (a,c,b) is linked to F.
///      a ----/--+--\---- c       Its faces 0,1,2 are open front faces of the new tet, their
///            \  |  /  ^ normal     normals again pointing out of it.
///             \ | /   | of F
///               b      t (outside)
///
/// For the convex hull of a Delaunay mesh the front faces are face 3 of the ghost tets.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

struct FrontOptions {
  /// Maximum number of points in an octree bucket (leaf). Small buckets prune finely but deepen
  /// the tree; 16..64 is a good range (32 measured best on uniform points). Must be >= 1.
  std::size_t bucket_size = 32;
  /// Order of the face queue; every order gives the same tetrahedra.
  /// - Sweep (default): faces are bucketed by their centroid along the longest axis of the
  ///   points' box and taken lowest slab first, last in first out within a slab. The front
  ///   stays a thin layer that moves across the domain, so the hash map of front faces stays
  ///   small and the octree and mesh memory touched are local (what makes 10^6 points scale).
  /// - DepthFirst: last in, first out.
  /// - BreadthFirst: first in, first out; grows in shells from the initial front, as in the
  ///   paper's snapshots.
  enum class Order { Sweep, DepthFirst, BreadthFirst } order = Order::Sweep;
};

struct FrontStats {
  std::size_t front_faces = 0;     ///< faces of the initial front
  std::size_t points = 0;          ///< candidate points (given points plus front vertices)
  std::size_t tets = 0;            ///< tetrahedra created
  std::size_t merges = 0;          ///< faces closed against an existing front face
  std::size_t nodes_visited = 0;   ///< octree nodes visited by the searches
  std::size_t points_tested = 0;   ///< points that passed the sphere test (orient3d calls)
  std::size_t insphere_calls = 0;  ///< candidate comparisons
  double octree_seconds = 0;       ///< building the octree
  double fill_seconds = 0;         ///< advancing the front
};

/// Raised for a front that cannot be filled. `face()` holds the offending front face's vertex
/// ids in front orientation (for OpenFront: the face holding the unmatched edge).
class FrontError : public Error {
 public:
  enum class Reason {
    NotOpen,       ///< a given face handle is not an open face of a live tet
    OpenFront,     ///< the front is not closed: a directed edge has no matching opposite edge
    NoInnerPoint,  ///< no candidate point lies strictly on the inner side of the face
    Overlap,       ///< the front overlaps itself (a face appears twice with one orientation,
                   ///< or the tets built exceed the volume the front encloses)
  };
  FrontError(Reason reason, std::array<VertexId, 3> face, const std::string& what)
      : Error(ErrorKind::Internal, what), reason_(reason), face_(face) {}
  Reason reason() const { return reason_; }
  const std::array<VertexId, 3>& face() const { return face_; }

 private:
  Reason reason_;
  std::array<VertexId, 3> face_;
};

/// Fill the region bounded by the closed front `front` (face handles, see the convention
/// above) with Delaunay tetrahedra on the candidate points `points` plus the front's vertices
/// (duplicates in `points` are ignored). New tets are linked to the front faces and to each
/// other; vertex hints of their vertices are set. When `created` is given, the new tet ids are
/// appended to it. Cost: O(candidates log candidates) for the octree plus the fill.
///
/// Throws FrontError (see Reason). On an error the tets made so far stay in the mesh (listed in
/// `created`); callers that need the mesh unchanged use `regrid`, which rolls back.
FrontStats advance_front(TetMesh& mesh, std::span<const FaceId> front,
                         std::span<const VertexId> points, const FrontOptions& options = {},
                         std::vector<TetId>* created = nullptr);

/// Make a front from triangles that belong to no tet yet (a conforming surface, DESIGN.md §7-8):
/// `triangles` holds 3 vertex ids per triangle, ordered so that the right-hand normal points
/// into the region to fill. Each triangle (a,b,c) gets a ghost tet (a,c,b,kGhost), whose face 3
/// reads (a,b,c); ghosts sharing an edge are linked to each other, each to one running along
/// the edge the other way (at an edge of more than two triangles, pairs in input order, which
/// is consistent but not the angular order around the edge). Returns the ghosts' faces 3, ready for
/// advance_front; after the fill the region is closed by ghosts like a point-set triangulation's
/// hull.
std::vector<FaceId> ghost_front(TetMesh& mesh, std::span<const VertexId> triangles);

}  // namespace delmesh
