#pragma once
/// \file
/// Traversal of a TetMesh by adjacency: local indices, the star of a vertex, a tet at an edge,
/// a marked depth-first search, the ring of tets around an edge (DESIGN.md §2: once, in the mesh
/// layer, for every layer that walks the mesh). Numbering as in tet_mesh.hpp.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

/// The local number (0..3) of vertex v in tet t, or -1 when t does not hold v.
inline int local_index(const TetMesh& mesh, TetId t, VertexId v) {
  for (int i = 0; i < 4; ++i)
    if (mesh.vertex(t, i) == v) return i;
  return -1;
}

/// Every live tet incident to v, ghosts included, found from the hint mesh.vertex_tet[v] by
/// crossing the faces that hold v, in `out` (cleared first; the hint's tet first, then in
/// breadth-first order). Empty when the hint is unset, not a live tet, or a tet without v.
void vertex_star(const TetMesh& mesh, VertexId v, std::vector<TetId>& out);
/// The same, returned.
std::vector<TetId> vertex_star(const TetMesh& mesh, VertexId v);

/// A live tet holding the edge (a, b) and the local indices of a and b in it (the first such
/// tet of vertex_star(a)); false when there is no such edge.
bool find_edge_tet(const TetMesh& mesh, VertexId a, VertexId b, TetId& t, int& ia, int& ib);

/// What a marked search does at face f of tet t.
enum class SearchStep { Skip, Cross, Stop };

/// Depth-first search over adjacency from `start`: each tet taken from the stack is passed to
/// `stop_at(t)` (true ends the search there), then each of its faces to `at_face(t, f)`
/// (Cross: push the neighbour unless already reached or there is none; Stop: end the search at
/// this tet). The tets reached are marked with kTetMarked while it runs (cleared before it
/// returns, however it returns), so the mesh must have none marked. Returns the tet the search
/// ended at, or kNone. `stack` is scratch; `seen` receives every tet reached, start first.
template <class StopAt, class AtFace>
TetId marked_search(TetMesh& mesh, TetId start, StopAt&& stop_at, AtFace&& at_face,
                    std::vector<TetId>& stack, std::vector<TetId>& seen) {
  struct Unmark {
    TetMesh& mesh;
    const std::vector<TetId>& tets;
    ~Unmark() {
      for (TetId t : tets) mesh.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
    }
  };
  stack.assign(1, start);
  seen.assign(1, start);
  mesh.tet_flags[start] |= kTetMarked;
  const Unmark unmark{mesh, seen};
  while (!stack.empty()) {
    const TetId t = stack.back();
    stack.pop_back();
    if (stop_at(t)) return t;
    for (int f = 0; f < 4; ++f) {
      const SearchStep step = at_face(t, f);
      if (step == SearchStep::Stop) return t;
      if (step == SearchStep::Skip) continue;
      const FaceId adj = mesh.adjacent(t, f);
      if (adj == kNone) continue;
      const TetId n = adj >> 2;
      if (mesh.tet_flags[n] & kTetMarked) continue;
      mesh.tet_flags[n] |= kTetMarked;
      seen.push_back(n);
      stack.push_back(n);
    }
  }
  return kNone;
}

namespace traversal_detail {
/// Parity of the permutation (p0, p1, p2, p3) of (0, 1, 2, 3): true when even.
inline bool even_permutation(int p0, int p1, int p2, int p3) {
  const int p[4] = {p0, p1, p2, p3};
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
  return inversions % 2 == 0;
}
}  // namespace traversal_detail

/// The tets around the edge (a, b) = (v(t,ia), v(t,ib)) of tet t, as a ring: tets[i] has the
/// vertices a, b, ring[i], ring[i+1 mod n], and (a, b, ring[i], ring[i+1]) is tets[i] up to an
/// even permutation (so orient3d(a, b, ring[i], ring[i+1]) > 0 for positive tets). The walk
/// goes from tets[i] across its face opposite ring[i]; `may_cross(tet, f)` is asked before
/// each face is crossed (false stops the walk: the edge is not interior to what the caller
/// allows), and the face must have a neighbour. False also when the ring has more than `max_n`
/// tets, does not close, repeats a vertex, or has fewer than three tets.
template <class MayCross>
bool edge_ring(const TetMesh& mesh, TetId t, int ia, int ib, std::size_t max_n,
               std::vector<TetId>& tets, std::vector<VertexId>& ring, MayCross&& may_cross) {
  tets.clear();
  ring.clear();
  const VertexId a = mesh.vertex(t, ia), b = mesh.vertex(t, ib);
  int ic = -1, id = -1;
  for (int i = 0; i < 4; ++i)
    if (i != ia && i != ib) (ic < 0 ? ic : id) = i;
  if (!traversal_detail::even_permutation(ia, ib, ic, id)) std::swap(ic, id);
  tets.push_back(t);
  ring.push_back(mesh.vertex(t, ic));
  ring.push_back(mesh.vertex(t, id));
  // Walk: from tet i cross its face opposite ring[i] (it holds a, b, ring[i+1]).
  for (;;) {
    const TetId cur = tets.back();
    const int opposite = local_index(mesh, cur, ring[ring.size() - 2]);
    if (opposite < 0 || !may_cross(cur, opposite)) return false;
    const FaceId adj = mesh.adjacent(cur, opposite);
    if (adj == kNone) return false;
    const TetId next = adj >> 2;
    if (next == t) break;
    if (tets.size() >= max_n) return false;
    const VertexId last = ring.back();
    VertexId apex = kNone;
    for (int i = 0; i < 4; ++i) {
      const VertexId v = mesh.vertex(next, i);
      if (v != a && v != b && v != last) apex = v;
    }
    if (apex == kNone) return false;
    tets.push_back(next);
    ring.push_back(apex);
  }
  // The walk closed at t: ring.back() is ring[0] again.
  if (ring.size() != tets.size() + 1 || ring.back() != ring.front()) return false;
  ring.pop_back();
  for (std::size_t i = 0; i < ring.size(); ++i)
    for (std::size_t j = i + 1; j < ring.size(); ++j)
      if (ring[i] == ring[j]) return false;
  return tets.size() >= 3;
}

}  // namespace delmesh
