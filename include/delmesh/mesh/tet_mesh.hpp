#pragma once
/// \file
/// TetMesh: the tetrahedral mesh storage shared by every layer (DESIGN.md §3).
///
/// Struct of arrays with 32-bit indices. The convex hull (or any boundary the algorithm leaves
/// open) is closed by *ghost* tetrahedra on the vertex at infinity, `kGhost`, so point location
/// and insertion have no boundary cases.
///
/// Local numbering — the one convention used everywhere in delmesh:
///
///                 v3
///                 /|\            A tet (v0,v1,v2,v3) is *positively oriented*:
///                / | \             orient3d(v0,v1,v2,v3) > 0 (positive signed volume).
///               /  |  \          Face f is the face opposite vertex f. Its vertices, in the
///              /   |   \           order kFaceVertex[f], are counterclockwise seen from
///             /    |    \          outside the tet: the face normal by the right-hand rule
///           v0-----|-----v2        points away from v_f, so orient3d(face, v_f) < 0.
///             \    |    /
///              \   |   /         kFaceVertex = { {1,2,3}, {0,3,2}, {0,1,3}, {0,2,1} }
///               \  |  /
///                \ | /           A ghost tet has kGhost as vertex 3: (a,b,c,kGhost), where
///                 \|/              (a,b,c) = face 3 of the real neighbour, reversed; i.e. the
///                 v1               real tet across face 3 sees (a,b,c) as its outward face, and
///                                  orient3d(a,b,c,q) < 0 for every q inside the hull.
///
/// Adjacency: `tet_adjacent[4t+f] = 4t'+f'` means face f of tet t is face f' of tet t'.
/// Crossing a face is one load; `adj >> 2` is the tet, `adj & 3` its face.
/// Deleted tets are flagged and kept on a free list for reuse.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace delmesh {

using VertexId = std::uint32_t;
using TetId = std::uint32_t;
/// Face handle 4t+f: face f of tet t.
using FaceId = std::uint32_t;

/// No vertex / no tet / no face.
inline constexpr std::uint32_t kNone = 0xFFFFFFFFu;
/// The vertex at infinity of ghost tetrahedra.
inline constexpr VertexId kGhost = 0xFFFFFFFEu;

/// Vertices of face f (opposite vertex f), counterclockwise seen from outside.
inline constexpr std::array<std::array<int, 3>, 4> kFaceVertex = {
    {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};

/// Per-tet flag bits. Bits 2-7 are free for an algorithm's own scratch flags, cleared before it
/// returns (the refinement's cavity search uses bit 7).
enum TetFlag : std::uint8_t {
  kTetDeleted = 1u << 0,  ///< slot is on the free list
  kTetMarked = 1u << 1,   ///< scratch bit for algorithms (cavity membership etc.); clear after use
};

struct TetMesh {
  // --- vertices ---------------------------------------------------------------------------
  std::vector<double> coords;     ///< 3 per vertex
  std::vector<TetId> vertex_tet;  ///< a live tet incident to each vertex (hint), or kNone

  // --- tetrahedra -------------------------------------------------------------------------
  std::vector<VertexId> tet_vertices;    ///< 4 per tet
  std::vector<FaceId> tet_adjacent;      ///< 4 per tet: 4t'+f' across face f, or kNone
  std::vector<std::uint8_t> tet_flags;   ///< TetFlag bits, 1 per tet
  std::vector<std::int32_t> tet_region;  ///< region tag per tet; empty when regions are unused
  std::vector<TetId> free_tets;          ///< deleted slots, reused by new_tet()

  // --- size ---------------------------------------------------------------------------------
  std::size_t num_vertices() const { return coords.size() / 3; }
  /// Slots, including deleted ones and ghosts.
  std::size_t num_tet_slots() const { return tet_flags.size(); }
  std::size_t num_live_tets() const { return tet_flags.size() - free_tets.size(); }
  /// Live tets without the vertex at infinity. O(slots).
  std::size_t num_real_tets() const;

  // --- access -------------------------------------------------------------------------------
  const double* point(VertexId v) const { return coords.data() + 3 * std::size_t(v); }
  VertexId vertex(TetId t, int i) const { return tet_vertices[4 * std::size_t(t) + i]; }
  FaceId adjacent(TetId t, int f) const { return tet_adjacent[4 * std::size_t(t) + f]; }
  bool is_deleted(TetId t) const { return (tet_flags[t] & kTetDeleted) != 0; }
  /// Ghost tets carry kGhost as vertex 3.
  bool is_ghost(TetId t) const { return tet_vertices[4 * std::size_t(t) + 3] == kGhost; }

  // --- modification ---------------------------------------------------------------------------
  VertexId add_vertex(const double* p);
  /// A tet slot with the given vertices and no neighbours; reuses a deleted slot when possible.
  TetId new_tet(VertexId a, VertexId b, VertexId c, VertexId d);
  void delete_tet(TetId t);
  /// Make face fa of tet a and face fb of tet b neighbours (both directions).
  void link(TetId a, int fa, TetId b, int fb) {
    tet_adjacent[4 * std::size_t(a) + fa] = 4 * b + static_cast<FaceId>(fb);
    tet_adjacent[4 * std::size_t(b) + fb] = 4 * a + static_cast<FaceId>(fa);
  }
  /// Drop deleted slots and renumber tets (adjacency and vertex hints follow).
  void compact();
  void clear();
};

}  // namespace delmesh
