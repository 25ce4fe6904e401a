/// \file
/// Bowyer–Watson Delaunay tetrahedralization (DESIGN.md §5), organised as in HXT (Marot,
/// Pellerin, Remacle 2018, "One machine, one minute, three billion tetrahedra"):
/// BRIO + Hilbert insertion order, visibility walk from the last created tet, cavity by BFS over
/// the tets in conflict, retriangulation as the star of the new point reusing the cavity's slots,
/// adjacency of the new tets rebuilt locally: the boundary vertices get small local numbers and
/// a stride² table indexed by directed boundary edge pairs the new tets (a hash table on edges
/// for the rare huge cavity).
///
/// Inside the kernel the vertices are numbered along the Hilbert curve (internal id k = k-th
/// distinct point on the curve, whatever its BRIO round) with a private copy of their
/// coordinates in that order (32-byte records that also hold the local-numbering tag and the
/// input index), so that the points touched by one insertion sit close together in memory.
/// Simulation of Simplicity always receives the input indices, so the tie-breaking (and hence
/// the result) does not depend on the insertion order. The tets are renumbered to input indices
/// at the end. docs/delaunay.md has the measurements behind these choices.
///
/// Memory (per tet at the peak, ~40 bytes for uniform points): 16 vertex ids + 16 adjacency +
/// 1 flag byte per slot, slots reserved once for 6.85 tets per point; per point 32 bytes of
/// vertex record, 4 + 4 for the curve order and the insertion sequence, 4 for duplicate_of.

#include "delmesh/delaunay/delaunay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "delaunay/filters.hpp"
#include "delaunay/hilbert_sort.hpp"
#include "delaunay/huge_pages.hpp"
#include "delmesh/geom/predicates.hpp"
#include "mesh/stopwatch.hpp"

namespace delmesh {

namespace {

/// Marks used during one insertion, kept in the top bit of a vertex id in the tet's own vertex
/// row (vertex ids stay below 2^31; kGhost, which has that bit, is only ever vertex 3): the row
/// is loaded anyway to test the tet, so membership costs no access to a separate flag array.
/// Vertex 0 carries "in the cavity", vertex 1 "tested, not in conflict". Cavity rows are
/// overwritten by the new tets; the other marks are cleared before the next insertion.
constexpr VertexId kMark = 0x80000000u;
constexpr VertexId kIdMask = 0x7FFFFFFFu;

/// For a new tet whose apex (the new point) is at position f, and one of its faces g != f (all of
/// which contain the apex): the two other vertex positions of face g. Those two vertices form an
/// edge of the cavity boundary, shared by exactly two boundary faces, hence two new tets.
struct FaceEdges {
  int a[4][4];
  int b[4][4];
};
constexpr FaceEdges make_face_edges() {
  FaceEdges e{};
  for (int f = 0; f < 4; ++f)
    for (int g = 0; g < 4; ++g) {
      int k = 0;
      int out[2] = {0, 0};
      for (int i = 0; i < 4; ++i)
        if (i != f && i != g && k < 2) out[k++] = i;
      e.a[f][g] = out[0];
      e.b[f][g] = out[1];
    }
  return e;
}
constexpr FaceEdges kFaceEdges = make_face_edges();

/// One face of the cavity boundary: the new tet it becomes (the cavity tet's vertices with the
/// vertex opposite the face replaced by the new point, so the orientation is kept) and the face
/// handle of the tet outside.
struct BoundaryFace {
  VertexId v[4];
  FaceId outside;
  std::uint32_t face;
  TetId tet;              ///< the new tet's slot
  std::uint8_t local[3];  ///< local numbers of the face's vertices, in kFaceVertex order
};

/// For a new tet with its apex at position f and a face g != f: the other two positions of face
/// g in the face's counterclockwise order (kFaceVertex) starting after the apex. The neighbour
/// across that face sees the same edge reversed.
struct ApexEdges {
  int e[4][4][2];
};
constexpr ApexEdges make_apex_edges() {
  ApexEdges r{};
  for (int f = 0; f < 4; ++f)
    for (int g = 0; g < 4; ++g) {
      if (g == f) continue;
      const auto& fv = kFaceVertex[g];
      int at = 0;
      while (fv[at] != f) ++at;
      r.e[f][g][0] = fv[(at + 1) % 3];
      r.e[f][g][1] = fv[(at + 2) % 3];
    }
  return r;
}
constexpr ApexEdges kApexEdgeTable = make_apex_edges();
constexpr const auto& kApexEdge = kApexEdgeTable.e;

/// kApexEdge in terms of the boundary face: for a new tet with its apex at position f, its face
/// g = kFaceVertex[f][j] (j = 0, 1, 2) holds the apex and the directed edge from face vertex
/// e[f][j][0] to face vertex e[f][j][1], both indices into kFaceVertex[f].
struct FaceEdgeOrder {
  std::uint8_t e[4][3][2];
};
constexpr FaceEdgeOrder make_face_edge_order() {
  FaceEdgeOrder r{};
  for (int f = 0; f < 4; ++f)
    for (int j = 0; j < 3; ++j) {
      const int g = kFaceVertex[f][j];
      for (int s = 0; s < 2; ++s) {
        int at = 0;
        while (kFaceVertex[f][at] != kApexEdge[f][g][s]) ++at;
        r.e[f][j][s] = static_cast<std::uint8_t>(at);
      }
    }
  return r;
}
constexpr FaceEdgeOrder kFaceEdgeOrderTable = make_face_edge_order();
constexpr const auto& kFaceEdgeOrder = kFaceEdgeOrderTable.e;

/// Largest local vertex numbering of the fast retriangulation path (its table has stride² slots).
constexpr std::size_t kMaxLocalStride = 128;

struct EdgeSlot {
  std::uint64_t key;
  FaceId face;
  std::uint32_t stamp;
};

using detail::advise_huge_pages;
using detail::reserve_huge;

/// A vertex as the kernel stores it: 32 bytes, aligned, so that one access brings its
/// coordinates and its per-insertion tag in one cache line. The tag is read right after the
/// coordinates (the conflict tests load them), so in a separate array it was a cache miss per
/// boundary vertex.
struct alignas(32) KernelPoint {
  double c[3];
  /// Local number in the current insertion: (insertion stamp << 8 | local number).
  std::uint32_t tag;
  /// Input index, for Simulation of Simplicity.
  VertexId input;
};
static_assert(sizeof(KernelPoint) == 32);

/// Larger than any squared distance between input points (coordinates are within
/// geom::coordinate_in_range), and the coordinates of the ghost vertex's slot: a face with the
/// ghost vertex is farther from every point than any real face, without overflow.
constexpr double kFar = 1e300;
constexpr double kGhostCoordinate = 1e149;

class Kernel {
 public:
  /// `pts` holds num_points vertices in curve order plus one slot for the ghost vertex's tag.
  Kernel(KernelPoint* pts, std::size_t num_points, TetMesh& mesh, const DelaunayOptions& options,
         DelaunayStats& stats)
      : pts_(pts), mesh_(mesh), stats_(stats) {
    double lo[3] = {pts[0].c[0], pts[0].c[1], pts[0].c[2]}, hi[3] = {lo[0], lo[1], lo[2]};
    for (std::size_t i = 0; i < num_points; ++i)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], pts[i].c[k]);
        hi[k] = std::max(hi[k], pts[i].c[k]);
      }
    bounds_ = detail::static_bounds(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    const std::uint64_t seed = options.seed;
    rng_ = static_cast<std::uint32_t>(seed ^ (seed >> 32)) | 1u;
    // Expected tets per point of a Poisson point process is 24π²/35 ≈ 6.77; a bounded sample has
    // a small boundary deficit, plus the hull's ghosts. Reserving once keeps the peak footprint
    // predictable (growth beyond is by a quarter, never by doubling).
    const double per_point = std::clamp(options.reserve_tets_per_point, 0.0, 64.0);
    const std::size_t est = static_cast<std::size_t>(per_point * double(num_points)) + 256;
    mesh_.tet_vertices.reserve(4 * est);
    mesh_.tet_adjacent.reserve(4 * est);
    mesh_.tet_flags.reserve(est);
    advise_huge_pages(mesh_.tet_vertices.data(), 4 * est * sizeof(VertexId));
    advise_huge_pages(mesh_.tet_adjacent.data(), 4 * est * sizeof(FaceId));
    advise_huge_pages(mesh_.tet_flags.data(), est);
    cavity_.reserve(256);
    boundary_.reserve(256);
    outside_.reserve(256);
    resize_table(256);
    local_table_.resize(stride_ * stride_);
    ghost_slot_ = static_cast<std::uint32_t>(num_points);
    num_tags_ = num_points + 1;
  }

  /// The first tet on internal vertices first[0..3] (not coplanar) and its four ghosts.
  void initial_tet(const VertexId* first) {
    VertexId v[4] = {first[0], first[1], first[2], first[3]};
    if (orient(point(v[0]), point(v[1]), point(v[2]), point(v[3])) < 0) std::swap(v[0], v[1]);
    const TetId t0 = new_slot();
    set_tet(t0, v[0], v[1], v[2], v[3]);
    next_stamp();
    for (int f = 0; f < 4; ++f) {
      const TetId g = new_slot();
      const auto& fv = kFaceVertex[f];
      set_tet(g, v[fv[0]], v[fv[1]], v[fv[2]], kGhost);
      link(4 * t0 + f, 4 * g + 3);
      for (int h = 0; h < 3; ++h) {
        const VertexId* gv = &vert_[4 * std::size_t(g)];
        match_edge(gv[kFaceEdges.a[3][h]], gv[kFaceEdges.b[3][h]], 4 * g + h);
      }
    }
    last_ = t0;
  }

  /// Insert internal vertex k; `next` (or kNone) is the vertex inserted after it, towards which
  /// the next walk will start.
  void insert(VertexId k, VertexId next) {
    const double* p = point(k);
    const TetId start = locate(last_, p);

    // Cavity: BFS over the tets whose circumsphere contains p (ghosts: see conflict()).
    cavity_.clear();
    boundary_.clear();
    outside_.clear();
    vert_[4 * std::size_t(start)] |= kMark;
    cavity_.push_back(start);
    for (int f = 0; f < 4; ++f)
      __builtin_prefetch(&vert_[4 * std::size_t(adj_[4 * std::size_t(start) + f] >> 2)]);
    for (std::size_t i = 0; i < cavity_.size(); ++i) {
      const TetId c = cavity_[i];
      const VertexId* cv = &vert_[4 * std::size_t(c)];
      // Software pipeline over the cache misses: the adjacency row of a tet is requested when it
      // joins the cavity, the vertex rows of its neighbours two tets before it is processed
      // (two ahead measured faster than one or three on 1M uniform points).
      if (i + 2 < cavity_.size()) {
        const FaceId* na = &adj_[4 * std::size_t(cavity_[i + 2])];
        for (int f = 0; f < 4; ++f) __builtin_prefetch(&vert_[4 * std::size_t(na[f] >> 2)]);
      }
      const VertexId c0 = cv[0] & kIdMask, c1 = cv[1], c2 = cv[2], c3 = cv[3];
#pragma GCC unroll 4
      for (int f = 0; f < 4; ++f) {
        const FaceId adj = adj_[4 * std::size_t(c) + f];
        const TetId n = adj >> 2;
        VertexId* nv = &vert_[4 * std::size_t(n)];
        if (nv[0] & kMark) continue;  // in the cavity
        if (!(nv[1] & kMark)) {
          if (conflict(n, p, k)) {
            nv[0] |= kMark;
            cavity_.push_back(n);
            __builtin_prefetch(&adj_[4 * std::size_t(n)]);
            continue;
          }
          nv[1] |= kMark;
          outside_.push_back(n);
        }
        BoundaryFace& b = boundary_.emplace_back();
        b.v[0] = c0;
        b.v[1] = c1;
        b.v[2] = c2;
        b.v[3] = c3;
        b.v[f] = k;
        b.outside = adj;
        b.face = static_cast<std::uint32_t>(f);
      }
    }
    stats_.cavity_tets += cavity_.size();
    stats_.outside_tests += outside_.size();

    // Star of p: one tet per boundary face, in the cavity's slots first.
    const std::size_t nb = boundary_.size();
    // Slots for the new tets beyond the cavity's own, taken up front so that the loops below
    // read every slot from cavity_.
    for (std::size_t j = cavity_.size(); j < nb; ++j) cavity_.push_back(new_slot());
    // The boundary is a triangulated sphere (ghost vertex included): nb/2 + 2 vertices.
    const std::size_t num_local = nb / 2 + 2;
    TetId t = kNone;
    if (num_local <= kMaxLocalStride) {
      if (num_local > stride_) {
        while (stride_ < num_local) stride_ *= 2;
        local_table_.resize(stride_ * stride_);
      }
      next_tag_stamp();
      // Fast path: number the boundary vertices locally; the new tet with apex face edge x→y
      // (seen from outside that face, apex first) meets the one with y→x: a stride² table
      // indexed by the directed edge, written in one pass and read in a second, no probing.
      // The same pass picks the next walk's start (see facing()): the face vertices' tags and
      // coordinates share a cache line. Loops run over the face's three vertices through
      // kFaceVertex, without a data-dependent test against the apex position.
      const double* q = next != kNone ? point(next) : p;
      const double q3[3] = {3 * q[0], 3 * q[1], 3 * q[2]};
      double best = kFar;
      TetId start_next = kNone;
      for (std::size_t j = 0; j < nb; ++j) {
        t = cavity_[j];
        BoundaryFace& b = boundary_[j];
        b.tet = t;
        std::memcpy(&vert_[4 * std::size_t(t)], b.v, sizeof b.v);
        const int f = static_cast<int>(b.face);
        link(4 * t + b.face, b.outside);
        const auto& fv = kFaceVertex[f];
        KernelPoint& x0 = vertex_or_ghost(b.v[fv[0]]);
        KernelPoint& x1 = vertex_or_ghost(b.v[fv[1]]);
        KernelPoint& x2 = vertex_or_ghost(b.v[fv[2]]);
        b.local[0] = local_id(x0);
        b.local[1] = local_id(x1);
        b.local[2] = local_id(x2);
        const double cx = x0.c[0] + x1.c[0] + x2.c[0] - q3[0];
        const double cy = x0.c[1] + x1.c[1] + x2.c[1] - q3[1];
        const double cz = x0.c[2] + x1.c[2] + x2.c[2] - q3[2];
        const double d = cx * cx + cy * cy + cz * cz;
        start_next = d < best ? t : start_next;
        best = d < best ? d : best;
        const auto& e = kFaceEdgeOrder[f];
#pragma GCC unroll 3
        for (int i = 0; i < 3; ++i) {
          const std::size_t key = b.local[e[i][0]] * stride_ + b.local[e[i][1]];
          local_table_[key] = 4 * t + static_cast<FaceId>(fv[i]);
        }
      }
      for (std::size_t j = 0; j < nb; ++j) {
        const BoundaryFace& b = boundary_[j];
        const int f = static_cast<int>(b.face);
        const auto& fv = kFaceVertex[f];
        const auto& e = kFaceEdgeOrder[f];
#pragma GCC unroll 3
        for (int i = 0; i < 3; ++i) {
          const std::size_t key = b.local[e[i][1]] * stride_ + b.local[e[i][0]];
          adj_[4 * std::size_t(b.tet) + fv[i]] = local_table_[key];
        }
      }
      last_ = start_next;
    } else {
      // Large cavity: hash the boundary edges.
      if (4 * nb > table_.size()) resize_table(4 * nb);
      next_stamp();
      for (std::size_t j = 0; j < nb; ++j) {
        t = cavity_[j];
        BoundaryFace& b = boundary_[j];
        b.tet = t;
        std::memcpy(&vert_[4 * std::size_t(t)], b.v, sizeof b.v);
        const int f = static_cast<int>(b.face);
        link(4 * t + b.face, b.outside);
        for (int g = 0; g < 4; ++g) {
          if (g == f) continue;
          match_edge(b.v[kFaceEdges.a[f][g]], b.v[kFaceEdges.b[f][g]],
                     4 * t + static_cast<FaceId>(g));
        }
      }
      last_ = next != kNone ? facing(next) : t;
    }
    // A cavity crossed by many interior edges can hold more tets than its boundary has faces
    // (the tet count of the closed triangulation is E - V): park the spare slots.
    for (std::size_t j = nb; j < cavity_.size(); ++j) {
      flag_[cavity_[j]] = kTetDeleted;
      mesh_.free_tets.push_back(cavity_[j]);
    }
    for (const TetId n : outside_) vert_[4 * std::size_t(n) + 1] &= kIdMask;
  }

  /// The new tet the walk to q (the next point) starts from: the one whose boundary face
  /// (opposite the new point) has its centroid nearest to q, ghost faces excluded, so that the
  /// walk leaves the new point's star on q's side. This halves the walk (about 4 tets per point
  /// instead of 7.7 from an arbitrary new tet, uniform points); the data are in cache.
  TetId facing(VertexId q_id) const {
    const double* q = point(q_id);
    double best = 1e308;
    TetId tet = boundary_[0].tet;
    for (const BoundaryFace& b : boundary_) {
      double c[3] = {-3 * q[0], -3 * q[1], -3 * q[2]};
      bool ghost = false;
      for (int i = 0; i < 4; ++i) {
        if (i == static_cast<int>(b.face)) continue;
        if (b.v[i] == kGhost) {
          ghost = true;
          break;
        }
        const double* x = point(b.v[i]);
        c[0] += x[0];
        c[1] += x[1];
        c[2] += x[2];
      }
      const double d = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
      if (!ghost && d < best) {
        best = d;
        tet = b.tet;
      }
    }
    return tet;
  }

  /// Sum of the capacities of the working buffers, in bytes.
  std::size_t buffer_bytes() const {
    return cavity_.capacity() * sizeof(TetId) + boundary_.capacity() * sizeof(BoundaryFace) +
           outside_.capacity() * sizeof(TetId) + table_.capacity() * sizeof(EdgeSlot) +
           local_table_.capacity() * sizeof(FaceId);
  }

  /// Number of tet slots in use.
  std::size_t slots() const {
    return slots_;
  }

 private:
  const double* point(VertexId v) const {
    return pts_[v].c;
  }
  /// Vertex v, or for kGhost the extra slot (its tag, and coordinates kFar/3 so that a face on
  /// it is never the nearest).
  KernelPoint& vertex_or_ghost(VertexId v) {
    return pts_[v == kGhost ? ghost_slot_ : v];
  }

  /// Sign of orient3d(a,b,c,p): filtered, exact on uncertainty.
  [[gnu::always_inline]] int orient(const double* a, const double* b, const double* c,
                                    const double* p) {
    const double ad[3] = {a[0] - p[0], a[1] - p[1], a[2] - p[2]};
    const double bd[3] = {b[0] - p[0], b[1] - p[1], b[2] - p[2]};
    const double cd[3] = {c[0] - p[0], c[1] - p[1], c[2] - p[2]};
    const int s = detail::orient3d_filter(ad, bd, cd, bounds_.orient3d);
    if (s != 0) return s;
    ++stats_.exact_orient_calls;
    return to_int(geom::detail::orient3d_exact(a, b, c, p));
  }

  /// Is p (internal id k) strictly inside the circumsphere of real tet t (SoS on ties)?
  [[gnu::always_inline]] bool in_sphere(TetId t, const double* p, VertexId k) {
    const VertexId* v = &vert_[4 * std::size_t(t)];
    const double* a = point(v[0]);
    const double* b = point(v[1]);
    const double* c = point(v[2]);
    const double* d = point(v[3]);
    // KernelPoint rows are 32 bytes: each loads as one vector.
    const int s = detail::insphere_filter_rows(a, b, c, d, p, bounds_.insphere);
    if (s != 0) return s > 0;
    ++stats_.exact_insphere_calls;
    // The kernel's filter failed: straight to the exact stage.
    return geom::detail::insphere_sos_exact(a, b, c, d, p, pts_[v[0]].input, pts_[v[1]].input,
                                            pts_[v[2]].input, pts_[v[3]].input,
                                            pts_[k].input) == Sign::Positive;
  }

  /// Conflict of tet t with p. A ghost (a,b,c,∞) is in conflict when p is strictly beyond the
  /// hull face abc; when p is in its plane, exactly when p is in conflict with the real tet
  /// across abc: that tet's circumsphere meets the plane in the circumcircle of abc, so this is
  /// the limit of the sphere through a, b, c and a point receding to infinity, and it agrees
  /// with the lifted symbolic perturbation of insphere_sos.
  [[gnu::always_inline]] bool conflict(TetId t, const double* p, VertexId k) {
    const VertexId* v = &vert_[4 * std::size_t(t)];
    if (v[3] != kGhost) return in_sphere(t, p, k);
    const int s = orient(point(v[0]), point(v[1]), point(v[2]), p);
    if (s != 0) return s > 0;
    const TetId r = adj_[4 * std::size_t(t) + 3] >> 2;
    const VertexId* rv = &vert_[4 * std::size_t(r)];
    if (rv[0] & kMark) return true;
    if (rv[1] & kMark) return false;
    return in_sphere(r, p, k);
  }

  /// Visibility walk (Devillers, Pion, Teillaud 2002, "Walking in a triangulation") from tet t
  /// towards p, testing the faces in a random rotation. Returns a real tet whose closure holds p
  /// or a ghost whose hull face p is strictly beyond; either is in conflict with p.
  TetId locate(TetId t, const double* p) {
    int entry = 4;
    for (;;) {
      ++stats_.walk_steps;
      const VertexId* v = &vert_[4 * std::size_t(t)];
      if (v[3] == kGhost) {
        if (entry == 3 || orient(point(v[0]), point(v[1]), point(v[2]), p) > 0) return t;
        const FaceId adj = adj_[4 * std::size_t(t) + 3];
        t = adj >> 2;
        entry = static_cast<int>(adj & 3);
        continue;
      }
      double d[4][3];
      for (int i = 0; i < 4; ++i) {
        const double* q = point(v[i]);
        d[i][0] = q[0] - p[0];
        d[i][1] = q[1] - p[1];
        d[i][2] = q[2] - p[2];
      }
      const int first = static_cast<int>(next_random() >> 30);
      int next = -1;
      for (int j = 0; j < 4; ++j) {
        const int f = (first + j) & 3;
        if (f == entry) continue;
        const auto& fv = kFaceVertex[f];
        // p beyond face f  ⟺  orient3d(face f, p) > 0.
        int s = detail::orient3d_filter(d[fv[0]], d[fv[1]], d[fv[2]], bounds_.orient3d);
        if (s == 0) {
          ++stats_.exact_orient_calls;
          s = to_int(
              geom::detail::orient3d_exact(point(v[fv[0]]), point(v[fv[1]]), point(v[fv[2]]), p));
        }
        if (s > 0) {
          next = f;
          break;
        }
      }
      if (next < 0) return t;
      const FaceId adj = adj_[4 * std::size_t(t) + next];
      t = adj >> 2;
      entry = static_cast<int>(adj & 3);
    }
  }

  std::uint32_t next_random() {
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 17;
    rng_ ^= rng_ << 5;
    return rng_;
  }

  void set_tet(TetId t, VertexId a, VertexId b, VertexId c, VertexId d) {
    VertexId* v = &vert_[4 * std::size_t(t)];
    v[0] = a;
    v[1] = b;
    v[2] = c;
    v[3] = d;
    flag_[t] = 0;
  }

  void link(FaceId x, FaceId y) {
    adj_[x] = y;
    adj_[y] = x;
  }

  /// A fresh slot at the end. The vectors grow in blocks within the capacity reserved up front;
  /// beyond it by a quarter, never by doubling.
  TetId new_slot() {
    if (!mesh_.free_tets.empty()) {
      const TetId t = mesh_.free_tets.back();
      mesh_.free_tets.pop_back();
      flag_[t] = 0;
      return t;
    }
    if (slots_ == mesh_.tet_flags.size()) {
      const std::size_t cap = mesh_.tet_flags.capacity();
      const std::size_t chunk = std::max<std::size_t>(4096, slots_ / 64);
      std::size_t want = std::min(slots_ + chunk, cap);
      if (want == slots_) {  // the reservation is used up
        const std::size_t grown = cap + std::max(chunk, cap / 4);
        mesh_.tet_vertices.reserve(4 * grown);
        mesh_.tet_adjacent.reserve(4 * grown);
        mesh_.tet_flags.reserve(grown);
        advise_huge_pages(mesh_.tet_vertices.data(), 4 * grown * sizeof(VertexId));
        advise_huge_pages(mesh_.tet_adjacent.data(), 4 * grown * sizeof(FaceId));
        advise_huge_pages(mesh_.tet_flags.data(), grown);
        want = slots_ + chunk;
      }
      mesh_.tet_vertices.resize(4 * want);
      mesh_.tet_adjacent.resize(4 * want);
      mesh_.tet_flags.resize(want);
      vert_ = mesh_.tet_vertices.data();
      adj_ = mesh_.tet_adjacent.data();
      flag_ = mesh_.tet_flags.data();
    }
    return static_cast<TetId>(slots_++);
  }

 public:
  /// Fill the parked slots with the last live tets (in place, no extra memory) and drop the
  /// unused tail of the slot arrays (sizes only; the capacity stays), so the result has no
  /// deleted slots.
  void finish() {
    std::vector<TetId>& spare = mesh_.free_tets;
    std::sort(spare.begin(), spare.end());
    std::size_t live = slots_ - spare.size();
    std::size_t last = slots_;
    for (const TetId s : spare) {
      if (s >= live) break;
      do {
        --last;
      } while (flag_[last] & kTetDeleted);
      // Move tet `last` into slot s; its neighbours' back pointers follow.
      for (int f = 0; f < 4; ++f) {
        vert_[4 * std::size_t(s) + f] = vert_[4 * last + f];
        const FaceId a = adj_[4 * last + f];
        adj_[4 * std::size_t(s) + f] = a;
        adj_[a] = 4 * s + static_cast<FaceId>(f);
      }
      flag_[s] = flag_[last];
      flag_[last] = kTetDeleted;
    }
    spare.clear();
    slots_ = live;
    mesh_.tet_vertices.resize(4 * slots_);
    mesh_.tet_adjacent.resize(4 * slots_);
    mesh_.tet_flags.resize(slots_);
  }

 private:
  void resize_table(std::size_t min_size) {
    std::size_t size = 64;
    table_bits_ = 6;
    while (size < min_size) {
      size *= 2;
      ++table_bits_;
    }
    table_.assign(size, EdgeSlot{0, 0, 0});
    stamp_ = 0;
  }

  void next_stamp() {
    if (++stamp_ == 0) {
      std::fill(table_.begin(), table_.end(), EdgeSlot{0, 0, 0});
      stamp_ = 1;
    }
  }

  /// Face `face` of a new tet contains the apex and the edge {x, y}; the other new tet on that
  /// edge is linked when it was seen before, else this face waits in the table.
  void match_edge(VertexId x, VertexId y, FaceId face) {
    const std::uint64_t key = x < y ? (std::uint64_t{x} << 32 | y) : (std::uint64_t{y} << 32 | x);
    const std::size_t mask = table_.size() - 1;
    std::size_t h = static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ull) >> (64 - table_bits_));
    for (;;) {
      EdgeSlot& e = table_[h];
      if (e.stamp != stamp_) {
        e = {key, face, stamp_};
        return;
      }
      if (e.key == key) {
        link(face, e.face);
        return;
      }
      h = (h + 1) & mask;
    }
  }

  /// Local number of boundary vertex v in this insertion, assigned on first sight. A tag is
  /// (insertion stamp << 8 | local number), so stale tags need no clearing; branch-free, since
  /// whether a vertex was seen before is a coin toss for the branch predictor.
  std::uint8_t local_id(KernelPoint& x) {
    std::uint32_t& tag = x.tag;
    const std::uint32_t fresh = (tag >> 8) != tag_stamp_;
    // Select by mask: compilers turn the conditional into a branch.
    const std::uint32_t mask = 0u - fresh;
    const std::uint32_t id = (num_local_ & mask) | (tag & 0xFFu & ~mask);
    tag = tag_stamp_ << 8 | id;
    num_local_ += fresh;
    return static_cast<std::uint8_t>(id);
  }

  /// Start a new local numbering.
  void next_tag_stamp() {
    num_local_ = 0;
    if (++tag_stamp_ == (1u << 24)) {
      for (std::size_t i = 0; i < num_tags_; ++i) pts_[i].tag = 0;
      tag_stamp_ = 1;
    }
  }

  KernelPoint* pts_;
  detail::StaticBounds bounds_;
  TetMesh& mesh_;
  DelaunayStats& stats_;
  VertexId* vert_ = nullptr;
  FaceId* adj_ = nullptr;
  std::uint8_t* flag_ = nullptr;
  std::size_t slots_ = 0;
  TetId last_ = 0;
  std::uint32_t rng_ = 1;
  std::vector<TetId> cavity_;
  std::vector<BoundaryFace> boundary_;
  std::vector<TetId> outside_;
  std::vector<EdgeSlot> table_;
  int table_bits_ = 6;
  std::vector<FaceId> local_table_;
  std::size_t stride_ = 32;
  std::uint32_t ghost_slot_ = 0;
  std::size_t num_tags_ = 0;
  std::uint32_t tag_stamp_ = 0;
  std::uint32_t num_local_ = 0;
  std::uint32_t stamp_ = 0;
};

bool collinear(const double* a, const double* b, const double* c) {
  // Collinear in 3D iff collinear in each coordinate-plane projection (the three components of
  // (b-a)×(c-a)).
  for (int k = 0; k < 3; ++k) {
    const int i = k, j = (k + 1) % 3;
    const double a2[2] = {a[i], a[j]}, b2[2] = {b[i], b[j]}, c2[2] = {c[i], c[j]};
    if (geom::orient2d(a2, b2, c2) != Sign::Zero) return false;
  }
  return true;
}

}  // namespace

DelaunayResult delaunay(std::span<const double> xyz, const DelaunayOptions& options) {
  if (xyz.size() % 3 != 0)
    throw InvalidInputError("delaunay: coordinate count is not a multiple of 3");
  const std::size_t n = xyz.size() / 3;
  if (n >= kMark) throw InvalidInputError("delaunay: more than 2^31 - 1 points");

  DelaunayResult result;
  DelaunayStats& stats = result.stats;
  stats.num_points = n;
  auto t0 = std::chrono::steady_clock::now();

  SpatialOrder so = brio_hilbert_order(xyz, options.seed, options.spatial_sort);
  result.duplicate_of = std::move(so.duplicate_of);
  stats.num_duplicates = so.num_duplicates;
  // Internal vertex id = position along the curve; `order` maps it back to the input index.
  std::vector<VertexId> order = std::move(so.order);
  std::vector<std::uint32_t> sequence = std::move(so.insertion);
  const std::size_t m = order.size();
  const auto at = [&](std::size_t i) { return &xyz[3 * std::size_t(order[sequence[i]])]; };
  if (m < 4) throw DegenerateInputError("delaunay: fewer than four distinct points");

  // The first tet: points 0 and 1 of the sequence (distinct), the first point off their line,
  // the first point off their plane. Move the last two to places 2 and 3; the rest keep their
  // order.
  std::size_t i2 = 2;
  while (i2 < m && collinear(at(0), at(1), at(i2))) ++i2;
  if (i2 == m) throw DegenerateInputError("delaunay: all points are collinear");
  std::size_t i3 = i2 + 1;
  while (i3 < m && geom::orient3d(at(0), at(1), at(i2), at(i3)) == Sign::Zero) ++i3;
  if (i3 == m) throw DegenerateInputError("delaunay: all points are coplanar");
  std::rotate(sequence.begin() + 2, sequence.begin() + i2, sequence.begin() + i2 + 1);
  std::rotate(sequence.begin() + 3, sequence.begin() + i3, sequence.begin() + i3 + 1);

  std::vector<KernelPoint> pts;
  reserve_huge(pts, m + 1);
  pts.resize(m + 1);
  // A gather in curve order from the input order: one cache (and, for large inputs, TLB) miss
  // per point, requested well ahead.
  constexpr std::size_t kGatherAhead = 16;
  for (std::size_t i = 0; i < m; ++i) {
    if (i + kGatherAhead < m) __builtin_prefetch(&xyz[3 * std::size_t(order[i + kGatherAhead])]);
    KernelPoint& q = pts[i];
    std::memcpy(q.c, &xyz[3 * std::size_t(order[i])], 3 * sizeof(double));
    q.tag = 0;
    q.input = order[i];
  }
  pts[m] = KernelPoint{{kGhostCoordinate, kGhostCoordinate, kGhostCoordinate}, 0, kGhost};
  stats.sort_seconds = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();

  TetMesh& mesh = result.mesh;
  {
    Kernel kernel(pts.data(), m, mesh, options, stats);
    kernel.initial_tet(sequence.data());
    constexpr std::size_t kProgressEvery = std::size_t{1} << 16;
    for (std::size_t k = 4; k < m; ++k) {
      kernel.insert(sequence[k], k + 1 < m ? sequence[k + 1] : kNone);
      if (options.progress && k % kProgressEvery == 0) options.progress(k, m);
    }
    if (options.progress) options.progress(m, m);
    stats.peak_bytes = mesh.tet_vertices.capacity() * sizeof(VertexId) +
                       mesh.tet_adjacent.capacity() * sizeof(FaceId) + mesh.tet_flags.capacity() +
                       pts.capacity() * sizeof(KernelPoint) + order.capacity() * sizeof(VertexId) +
                       sequence.capacity() * sizeof(std::uint32_t) +
                       result.duplicate_of.capacity() * sizeof(VertexId) + kernel.buffer_bytes();
    kernel.finish();
  }
  std::vector<KernelPoint>().swap(pts);
  std::vector<std::uint32_t>().swap(sequence);

  // Renumber to input indices and take the vertex hints (the lowest real tet wins) in one
  // pass. The hints are written by internal id, which follows the curve like the tets do, and
  // scattered to input indices once per vertex: written by input index directly, they were
  // four random stores per tet.
  std::vector<TetId>& hint = mesh.vertex_tet;
  reserve_huge(hint, m);
  hint.assign(m, kNone);
  {
    VertexId* const tv = mesh.tet_vertices.data();
    const std::uint8_t* const flags = mesh.tet_flags.data();
    const VertexId* const to_input = order.data();
    for (std::size_t t = mesh.num_tet_slots(); t-- > 0;) {
      if (flags[t] & kTetDeleted) continue;
      VertexId* v = tv + 4 * t;
      if (v[3] == kGhost) {
        ++stats.num_ghost_tets;
        for (int i = 0; i < 3; ++i) v[i] = to_input[v[i]];
        continue;
      }
      ++stats.num_real_tets;
      for (int i = 0; i < 4; ++i) {
        hint[v[i]] = static_cast<TetId>(t);
        v[i] = to_input[v[i]];
      }
    }
  }
  {
    std::vector<TetId> by_input;
    reserve_huge(by_input, n);
    by_input.assign(n, kNone);
    for (std::size_t i = 0; i < m; ++i) by_input[order[i]] = hint[i];
    mesh.vertex_tet.swap(by_input);
  }
  std::vector<VertexId>().swap(order);
  reserve_huge(mesh.coords, xyz.size());
  mesh.coords.assign(xyz.begin(), xyz.end());
  stats.insert_seconds = seconds_since(t0);
  return result;
}

}  // namespace delmesh
