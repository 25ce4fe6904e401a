#pragma once
/// \file
/// Internals of the improve layer shared by its operation files. Not installed.
///
/// Ownership: improve_context.cpp (Context, quality helpers; stars and edge rings are the mesh
/// layer's, delmesh/mesh/traversal.hpp), smooth.cpp, perturb.cpp;
/// flips.cpp, edge_removal.cpp, multi_face_removal.cpp, vertex_insertion.cpp and
/// vertex_relocation.cpp (with cavity_star.hpp), pass_driver.cpp, compound.cpp and
/// failure_memo.cpp (the pass driver).
///
/// Conventions for every operation:
///   - it changes the mesh only if every new tet is positively oriented (exact orient3d) and
///     the smallest dihedral angle of the new tets is strictly larger than that of the tets
///     they replace (for smoothing/perturbation: of the vertex's star before and after);
///   - topological operations work only on tets of one region and never remove a face that
///     is a surface face (face_marker != kNoFaceMarker) or a face without neighbour (kNone);
///     the faces on the outside of the replaced set keep their markers on the new tets;
///   - new tets come from TetMesh::new_tet (slots reused), deleted ones go through
///     TetMesh::delete_tet; face_marker grows with the slots (grow_face_marker) and a deleted
///     slot's four entries are reset to kNoFaceMarker; tet_region is set on every new tet;
///     vertex_tet hints of the touched vertices point at live tets afterwards;
///   - on success the new tets (or, for vertex moves, the tets of the moved vertex's star) are
///     appended to `changed`, so the driver can queue them.
#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "delmesh/improve/improve.hpp"
#include "delmesh/mesh/tet_mesh.hpp"
#include "delmesh/mesh/traversal.hpp"
#include "delmesh/volume/mesh.hpp"

namespace delmesh::improve_detail {

/// How a vertex may move.
enum class Freedom : std::uint8_t {
  Free,     ///< interior vertex: anywhere (star stays valid)
  Facet,    ///< on exactly one facet plane, on no subsegment: within that plane
  Segment,  ///< a Steiner point on exactly two collinear subsegments: along their line
  Fixed,    ///< input / extra vertex, or where features meet
};

struct Context {
  MeshResult* result = nullptr;  ///< mesh, face_marker and tet_region are changed in place
  TetMesh& mesh() const { return result->mesh; }
  std::vector<int>& face_marker() const { return result->face_marker; }
  /// Per vertex. Empty vectors mean "every vertex Fixed" (the flips do not need them).
  std::vector<Freedom> freedom;
  /// Per vertex: the unit normal of its plane (Facet) or the unit direction of its line
  /// (Segment); unused otherwise.
  std::vector<std::array<double, 3>> axis;
  /// Per vertex: for Segment, the two neighbouring vertices along the subsegment line (a move
  /// stays strictly between them); kNone otherwise.
  std::vector<std::array<VertexId, 2>> segment_neighbors;
  std::mt19937 rng{1};
  /// Scratch for the operations (cleared by each user).
  std::vector<TetId> scratch_tets;
  /// Called, when set, by insert_vertex, relocate_vertex and slide_vertex right before they
  /// change the mesh, and cleared then (the compound stage saves the state there, so a first
  /// step that changes nothing costs no copy).
  std::function<void()> before_change;
  void about_to_change() {
    if (!before_change) return;
    const std::function<void()> f = std::move(before_change);
    before_change = nullptr;
    f();
  }

  bool is_surface_face(TetId t, int f) const {
    return result->face_marker[4 * std::size_t(t) + f] != kNoFaceMarker ||
           result->mesh.adjacent(t, f) == kNone;
  }
  Freedom freedom_of(VertexId v) const { return v < freedom.size() ? freedom[v] : Freedom::Fixed; }

  /// The smallest dihedral angle of tet slot t (min_dihedral(mesh(), t)), from `angle` when
  /// it is known there. With `cache_angles` (set by the pass driver) each value computed is
  /// kept. A kept value stays the current one because the mesh changes only through
  /// replace_tets (which keeps the new tets' angles), kill_tet and apply_move (which forget
  /// theirs); whatever else moves a vertex or rewrites a tet calls forget_angle for every tet
  /// it changes.
  double tet_angle(TetId t);
  void forget_angle(TetId t) {
    if (t < angle.size()) angle[t] = -1;
  }
  void keep_angle(TetId t, double a) {
    if (!cache_angles) return;
    if (t >= angle.size()) angle.resize(std::size_t(t) + 1, -1);
    angle[t] = a;
  }
  bool cache_angles = false;
  /// Per tet slot: its smallest dihedral angle, or -1 when not known.
  std::vector<double> angle;
};

/// The context of a mesh from mesh()/refine(): vertex freedoms from result.input_vertex /
/// extra_vertex (Fixed), result.segments (Segment or Fixed) and result.surface_triangles
/// (Facet: all incident surface triangles in one plane; else Fixed). (improve_context.cpp)
Context make_context(MeshResult& result, unsigned seed = 1);

/// The smallest dihedral angle of tet t in degrees (0 for a flat or inverted tet).
double min_dihedral(const TetMesh& mesh, TetId t);
/// The same for a tet given by its four points (used to evaluate candidates before creating
/// them); 0 when orient3d(a,b,c,d) <= 0 (exact).
double min_dihedral(const double* a, const double* b, const double* c, const double* d);

inline double Context::tet_angle(TetId t) {
  if (t < angle.size() && angle[t] >= 0) return angle[t];
  const double a = min_dihedral(mesh(), t);
  keep_angle(t, a);
  return a;
}

/// face_marker sized to 4 x mesh slots (new entries kNoFaceMarker).
void grow_face_marker(Context& ctx);
/// Delete tet t and reset its face_marker entries.
void kill_tet(Context& ctx, TetId t);

// --- topological operations (flips.cpp, edge_removal.cpp, multi_face_removal.cpp) ----------
/// 2-3 flip across face f of tet t (both tets of one region, f not a surface face).
bool flip23(Context& ctx, TetId t, int f, std::vector<TetId>& changed);
/// 3-2 flip removing edge (a,b), which must have exactly three tets around it.
bool flip32(Context& ctx, VertexId a, VertexId b, std::vector<TetId>& changed);
/// 4-4 flip of edge (a,b) with four tets around it (two choices of the new diagonal).
bool flip44(Context& ctx, VertexId a, VertexId b, std::vector<TetId>& changed);
/// Edge removal: the n tets around interior edge (a,b) (n <= 7 or so) replaced by the
/// triangulation of the ring polygon that maximises the worst new tet (dynamic programming
/// over the ring, Shewchuk's "Two discrete optimization algorithms for the topological
/// improvement of tetrahedral meshes"); 3-2 and 4-4 are its smallest cases.
bool remove_edge(Context& ctx, VertexId a, VertexId b, std::vector<TetId>& changed);
/// Multi-face removal around a face of tet t (the inverse of edge removal: faces between two
/// apexes replaced by an edge), when it improves the worst tet.
bool multi_face_removal(Context& ctx, TetId t, std::vector<TetId>& changed);

// --- vertex moves (smooth.cpp, perturb.cpp) -------------------------------------------------
/// Move v (within its freedom) to maximise the smallest dihedral angle of its star
/// (non-smooth ascent on the active set of worst angles, Freitag–Jones–Plassmann style, with
/// line search). Accepted only if the star's worst angle rises.
bool smooth_vertex(Context& ctx, VertexId v, std::vector<TetId>& changed);
/// Try random moves of v (within its freedom, radius a fraction of its shortest edge) and keep
/// the best one that raises the star's worst angle.
bool perturb_vertex(Context& ctx, VertexId v, std::vector<TetId>& changed);

// --- vertex insertion (vertex_insertion.cpp) --------------------------------------------------
/// Replace a small cavity around tet t (t and its neighbours inside its region, one or two
/// layers, never across a surface face) by the star of a new interior vertex placed where the
/// star's smallest dihedral angle is largest (Klingner & Shewchuk 2007). Accepted only when
/// that angle is above the cavity's and the star has at most `extra_bad` more tets below
/// `target` than the cavity (*cavity_bad receives the cavity's count). The new vertex is Free.
/// `looked_at`, when given, receives the vertices of every cavity searched (with repeats): the
/// search depends on nothing else, so while none of them moves or changes tets, a failed
/// search fails again. Without `require_gain` the best star found is inserted whatever its
/// worst angle and count (the first step of a compound operation, which the caller undoes
/// when the steps after it do not pay).
bool insert_vertex(Context& ctx, TetId t, std::size_t extra_bad, double target,
                   std::vector<TetId>& changed, std::size_t* cavity_bad,
                   std::vector<VertexId>* looked_at = nullptr, bool require_gain = true);

// --- vertex relocation (vertex_relocation.cpp) ----------------------------------------------
/// Remove the interior (Free) vertex v with a cavity around it (v's star, tet t and up to two
/// layers of face neighbours inside the region, never across a surface face) and fill the
/// cavity with the star of v at the point of the cavity's kernel where that star's smallest
/// dihedral angle is largest (compass search). v keeps its index. With `require_gain` refused
/// unless that angle is above the cavity's; without it the best star is applied whatever its
/// angle (the first step of a compound operation). The new tets go to `changed`;
/// *cavity_bad, when given, receives the count of replaced tets below `target`.
bool relocate_vertex(Context& ctx, VertexId v, TetId t, std::vector<TetId>& changed, double target,
                     std::size_t* cavity_bad = nullptr, bool require_gain = true);
/// Move the Segment vertex v to the point at fraction s (0 < s < 1) of the open interval
/// between its neighbours along its subsegment line, whatever its star's worst angle, when
/// every star tet stays positively oriented (exact); the star goes to `changed`. The first
/// step of a compound operation.
bool slide_vertex(Context& ctx, VertexId v, double s, std::vector<TetId>& changed);

}  // namespace delmesh::improve_detail
