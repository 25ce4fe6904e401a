#pragma once
/// \file
/// Shared machinery of the topological operations (flips.cpp, edge_removal.cpp,
/// multi_face_removal.cpp) and the entry points the pass driver uses with a known tet.
/// Not installed.
///
/// Every topological operation of this layer replaces a small set of tets (a "cavity" whose
/// vertices all lie on its boundary) by another triangulation of the same boundary.
/// replace_tets does that once for all of them: it checks the conventions of
/// improve_detail.hpp and re-links the new tets.
#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "improve/improve_detail.hpp"

namespace delmesh::improve_detail {

/// Replace `old_tets` (distinct live tets) by tets with the vertex quadruples `fresh`.
/// Refused (false, mesh untouched) unless: every old tet has the region of the first; no face
/// between two old tets is a surface face; every fresh tet is positively oriented (exact
/// orient3d); the smallest dihedral angle of the fresh tets is strictly larger than that of
/// the old ones; and the faces match, i.e. every face of a fresh tet is either shared with
/// exactly one other fresh tet or is a boundary face of the old set, each boundary face used
/// once. With `target` > 0, also refused when more fresh tets than old ones have a smallest
/// dihedral angle below `target` degrees (so the driver's count of bad tets never grows).
/// Without `require_gain` neither quality test is made (a compound operation judges the
/// result of several steps; orientation and face matching are still checked).
/// The boundary faces keep their neighbours and markers; the new tets get the old region;
/// vertex hints of their vertices point at them; they are appended to `changed`.
bool replace_tets(Context& ctx, std::span<const TetId> old_tets,
                  std::span<const std::array<VertexId, 4>> fresh, std::vector<TetId>& changed,
                  double target = 0, bool require_gain = true);

/// The tets around the edge (v(t,ia), v(t,ib)) of tet t, as a ring (delmesh::edge_ring): tets[i]
/// has the vertices a, b, ring[i], ring[i+1 mod n], and orient3d(a, b, ring[i], ring[i+1]) > 0 (the
/// tet is (a, b, ring[i], ring[i+1]) up to an even permutation). False when the edge is not
/// interior to one region: a face around it is a surface face or has no neighbour, a tet of another
/// region is met, or the ring has more than `max_n` tets.
bool edge_ring(const Context& ctx, TetId t, int ia, int ib, std::size_t max_n,
               std::vector<TetId>& tets, std::vector<VertexId>& ring);

/// Largest ring remove_edge handles (the dynamic program is cubic in it).
inline constexpr std::size_t kMaxEdgeRing = 10;
/// Largest number of faces multi-face removal replaces.
inline constexpr std::size_t kMaxRemovedFaces = 8;

/// Edge removal of edge (v(t,ia), v(t,ib)) when its ring has between min_n and max_n tets
/// (`target` as in replace_tets).
bool remove_edge_of(Context& ctx, TetId t, int ia, int ib, std::size_t min_n, std::size_t max_n,
                    std::vector<TetId>& changed, double target = 0);

/// Multi-face removal starting at face f of tet t, replacing between 1 and max_faces faces
/// whose new edge has a ring of at least min_ring vertices (min_ring 3 with max_faces 1 is the
/// 2-3 flip; 4 with 2 the 4-4 flip seen from the other side; `target` as in replace_tets).
bool multi_face_of(Context& ctx, TetId t, int f, std::size_t min_ring, std::size_t max_faces,
                   std::vector<TetId>& changed, double target = 0);

}  // namespace delmesh::improve_detail
