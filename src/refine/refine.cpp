// Delaunay refinement of a boundary-conforming mesh (refine.hpp, DESIGN.md §9, docs/refine.md).
//
// Shewchuk 1998 ("Tetrahedral mesh generation by Delaunay refinement"), Si 2015 (TetGen):
// queues of encroached subsegments, lost subfacets, encroached subfacets and bad tets, served in
// that order. Refinement works on the Delaunay tetrahedralization of all vertices (the domain's
// tets and the tets outside it, up to the convex hull), so every insertion is a plain
// Bowyer–Watson cavity dug with the exact SoS insphere (vertex ids as indices, like the kernel
// and the checker) and the mesh stays Delaunay. The surface is kept apart from the tets: every
// facet is its own two-dimensional Delaunay triangulation (constrained by its subsegments),
// updated by two-dimensional Bowyer–Watson when a point is inserted on it. A tet circumcentre is
// never inserted if its cavity would cross a surface face (that subfacet is split instead); a
// point on a facet or subsegment may remove faces of other facets from the tetrahedralization —
// those subfacets are *lost* and are split in turn until every one is a face again (Shewchuk's
// recovery of missing subfacets), before any tet is split. Regions are read again, by flood fill
// bounded by the surface, over the tets made while a subfacet was lost. If a lost subfacet
// cannot be split (size floor), the run starts over in the conservative mode, where no cavity
// crosses a surface face of another facet and the mesh conforms after every insertion.

#include "delmesh/refine/refine.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/measures.hpp"
#include "delmesh/geom/predicates.hpp"
#include "refine/edge_index.hpp"

namespace delmesh {
namespace {

using geom::Vec3;
using refine_detail::EdgeFacetIndex;
using refine_detail::EdgeFacetKey;
using refine_detail::EdgeIndex;
using refine_detail::TriangleIndex;
using Key3 = refine_detail::TriKey;

std::uint64_t edge_key(VertexId a, VertexId b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}
VertexId key_lo(std::uint64_t k) {
  return static_cast<VertexId>(k >> 32);
}
VertexId key_hi(std::uint64_t k) {
  return static_cast<VertexId>(k & 0xFFFFFFFFu);
}

Key3 tri_key(VertexId a, VertexId b, VertexId c) {
  Key3 k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

struct TetKeyHash {
  std::size_t operator()(const std::array<VertexId, 4>& k) const {
    std::uint64_t h = 0x243F6A8885A308D3ull;
    for (VertexId v : k) h = (h ^ v) * 0x100000001B3ull + (h >> 29);
    return static_cast<std::size_t>(h);
  }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Region tag of the tets outside the domain (outside the surface, or in a volume hole) while
/// refining; they are dropped at the end.
constexpr std::int32_t kOutsideRegion = kOutsideRegionTag;
/// Fraction of the local spacing (Refiner::h_) below which no point is inserted.
constexpr double kFloorFraction = 1.0 / 32;
/// The same fraction near a small input angle, where the bound cannot be met: refinement
/// cascading towards the apex stops four halvings earlier (docs/refine.md, "the size floor").
constexpr double kApexFloorFraction = 1.0 / 2;
/// A lost subfacet or subsegment is split down to this fraction of the usual floor.
constexpr double kRecoveryFloorFactor = 1.0 / 16;
/// A point closer than this fraction of its expected insertion radius to a vertex is rejected
/// (a numerical accident: SoS ties, a circumcentre rounded onto a vertex).
constexpr double kTooClose = 1e-3;
/// Input angles (degrees) below which a vertex counts as a small-angle apex in reports.
constexpr double kSmallAngle = 60.0;
/// Times a blocked split is queued again behind the subfacet that blocks it.
constexpr int kMaxDeferrals = 1;
/// Remaining bad tets listed with their reasons.
constexpr std::size_t kMaxListed = 200;

/// Scratch bit of the cavity search: the tet was tested and is not in conflict (cleared when the
/// search ends; one of the bits TetFlag leaves to algorithms).
constexpr std::uint8_t kTetNoConflict = 1u << 7;

/// What a point is inserted as.
enum class Kind { Volume, Facet, Segment };

/// The cavity of a candidate point and what stopped it.
struct Cavity {
  std::vector<TetId> tets;
  std::vector<FaceId> boundary;  ///< cavity tet faces whose other side stays
  /// Cavity faces without a neighbour that get no new tet: subfacets being replaced on the
  /// outer boundary, and (on the full tetrahedralization) hull faces whose plane holds the point.
  std::vector<FaceId> open;
  /// Surface faces inside the cavity that are not being replaced: their subfacets are lost.
  std::vector<FaceId> lost;
  /// Subsegments inside the cavity (not on its boundary): lost (subsegment points only).
  std::vector<std::uint64_t> lost_segments;
  std::size_t replaced_faces = 0;  ///< faces of subfacets being replaced found in the cavity
  FaceId blocked = kNone;          ///< a surface face the cavity may not cross but would have to
  std::uint64_t encroached_segment = 0;  ///< a subsegment p encroaches (or would swallow)
  bool has_encroached_segment = false;
  FaceId encroached_face = kNone;  ///< a boundary surface face p encroaches
  const char* failure = nullptr;
  /// The point is in no tet's circumsphere where it was looked for: beyond the hull by
  /// rounding (another point of the same subsegment or subfacet may do).
  bool not_located = false;
  double nearest = 0;  ///< distance from p to the nearest cavity vertex
  /// Empty again, keeping the vectors' storage; room for a typical cavity.
  void reset() {
    for (auto* v : {&tets, &boundary, &open, &lost}) v->clear();
    lost_segments.clear();
    tets.reserve(64);
    boundary.reserve(128);
    replaced_faces = 0;
    blocked = kNone;
    encroached_segment = 0;
    has_encroached_segment = false;
    encroached_face = kNone;
    failure = nullptr;
    not_located = false;
    nearest = 0;
  }
};

/// A boundary face of a cavity at one of its edges, with the face's vertex off that edge.
struct EdgeUse {
  std::uint64_t key;
  FaceId face;
  VertexId apex;
  bool operator<(const EdgeUse& o) const { return key < o.key; }
};

/// Clears kTetMarked on the tets of a search when it goes out of scope (searches around an edge
/// mark the tets they visit instead of looking them up).
struct MarkGuard {
  TetMesh& mesh;
  const std::vector<TetId>& tets;
  ~MarkGuard() {
    for (TetId t : tets) mesh.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
  }
};

/// Generations of a tet slot kept in a queue item: the low bits of Refiner::tet_gen_.
constexpr std::uint32_t kGenBits = 28;
constexpr std::uint32_t kGenMask = (std::uint32_t{1} << kGenBits) - 1;
static_assert(kMaxDeferrals < (1 << (32 - kGenBits)));

/// A queued tet: its slot and the slot's generation then (16 bytes, so the heap stays small).
/// The slot still holds the queued tet when its generation is unchanged: a slot's generation
/// grows whenever its tet is deleted, and a tet made later has the newer point, so it is never
/// the queued one again. Generations are kept modulo 2^28: a stale item would be taken for the
/// slot's tet only if the slot were deleted a multiple of 2^28 times while the item waited.
struct QueueItem {
  double priority;
  TetId tet;
  std::uint32_t gen : kGenBits;
  std::uint32_t retries : 32 - kGenBits;  ///< times re-queued after its split was deferred
  bool operator<(const QueueItem& o) const { return priority < o.priority; }
};

/// A surface triangle to be created: directed edge (u,v) of the triangle it replaces, so the
/// fan keeps the facet's orientation and the regions on its sides.
struct FanEdge {
  std::uint32_t facet;
  VertexId u, v;
  std::uint32_t source;  ///< the replaced triangle
};

class Refiner {
 public:
  /// `crossing`: points on facets and subsegments may remove faces of other facets from the
  /// tetrahedralization (recovered afterwards); false: the conservative mode.
  /// `handed`: the full tetrahedralization from mesh() (MeshResult::full_triangulation), taken
  /// when it matches the domain mesh; else, or when null or empty, it is computed again.
  Refiner(MeshResult& r, const RefineOptions& opt, RefineStats& st, bool crossing,
          TetMesh* handed = nullptr)
      : r_(r), m_(r.mesh), opt_(opt), st_(st), crossing_(crossing), handed_(handed) {}

  /// False when a lost subfacet or subsegment could not be recovered (the result is then
  /// unusable and refinement must start over in the conservative mode).
  bool run();

 private:
  // --- setup -------------------------------------------------------------------------------
  void build_maps();
  void compute_floors();
  void compute_input_angles();
  /// Replace the domain mesh by the Delaunay tetrahedralization of its vertices, outside tets
  /// tagged kOutsideRegion. False (mesh untouched) when the domain's tets are not all in it.
  bool build_full_triangulation();
  /// Take `f` (MeshResult::full_triangulation) as the full tetrahedralization: true (and `f`
  /// moved into the mesh) when it has the domain mesh's coordinates, no free slot, ghosts and
  /// outside tets tagged kOutsideRegion, and its other tets are the domain tets in slot order
  /// (same vertices in the same order, same regions). False: nothing changed.
  bool take_full_triangulation(TetMesh& f);
  void build_surface();
  /// Capacity for the arrays that grow with every insertion, several times their initial
  /// size, so they are not copied (and their new memory touched) at every doubling.
  void reserve_growth();

  // --- geometry helpers ----------------------------------------------------------------------
  const double* pt(VertexId v) const { return m_.point(v); }
  bool is_surface(FaceId f) const { return r_.face_marker[f] != kNoFaceMarker; }
  bool is_outside(TetId t) const { return m_.tet_region[t] == kOutsideRegion; }
  /// The queued tet is still live, inside, and the one that was queued (same generation).
  bool still_queued_tet(const QueueItem& item) const {
    const TetId t = item.tet;
    return t < m_.num_tet_slots() && !m_.is_deleted(t) && !is_outside(t) &&
           (tet_gen_[t] & kGenMask) == item.gen;
  }
  QueueItem queue_item(double priority, TetId t) const {
    return {priority, t, tet_gen_[t] & kGenMask, 0};
  }
  /// Edge k is a live subsegment: read from the ends' subsegment lists (seg_ends_), the index
  /// probed only when both ends have more than two.
  bool is_segment(std::uint64_t k) const {
    VertexId a = key_lo(k), b = key_hi(k);
    if (b >= seg_ends_.size()) return false;  // a is smaller; kGhost is beyond every vertex
    if (seg_ends_[a][0] == kManyEnds) std::swap(a, b);
    const std::array<VertexId, 2>& e = seg_ends_[a];
    if (e[0] == kManyEnds) return seg_index_.count(k) != 0;
    return e[0] == b || e[1] == b;
  }
  /// Records subsegment (a,b) in its ends' lists, or removes it.
  void link_segment_ends(VertexId a, VertexId b) {
    for (int i = 0; i < 2; ++i, std::swap(a, b)) {
      std::array<VertexId, 2>& e = seg_ends_[a];
      if (e[0] == kManyEnds) continue;
      if (e[0] == kNone)
        e[0] = b;
      else if (e[1] == kNone)
        e[1] = b;
      else
        e = {kManyEnds, kManyEnds};
    }
  }
  void unlink_segment_ends(VertexId a, VertexId b) {
    for (int i = 0; i < 2; ++i, std::swap(a, b)) {
      std::array<VertexId, 2>& e = seg_ends_[a];
      if (e[0] == kManyEnds) continue;
      if (e[0] == b) e[0] = e[1], e[1] = kNone;
      else if (e[1] == b) e[1] = kNone;
    }
  }
  Key3 face_key(FaceId f) const {
    const TetId t = f >> 2;
    const auto& fv = kFaceVertex[f & 3];
    return tri_key(m_.vertex(t, fv[0]), m_.vertex(t, fv[1]), m_.vertex(t, fv[2]));
  }
  std::uint32_t face_triangle(FaceId f) const {
    const std::uint32_t* ti = tri_index_.find(face_key(f));
    return ti ? *ti : kNone;
  }
  std::uint32_t face_facet(FaceId f) const {
    const std::uint32_t ti = face_triangle(f);
    return ti == kNone ? kNone : r_.surface_facet[ti];
  }
  /// 0 when face f lists the vertices of surface triangle ti in the same cyclic order, else 1.
  int face_side(FaceId f, std::uint32_t ti) const {
    const TetId t = f >> 2;
    const auto& fv = kFaceVertex[f & 3];
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
    const VertexId x = m_.vertex(t, fv[0]), y = m_.vertex(t, fv[1]);
    for (int k = 0; k < 3; ++k)
      if (v[k] == x) return v[(k + 1) % 3] == y ? 0 : 1;
    return 1;
  }
  bool conflict(TetId t, const double* p, VertexId pid) const {
    const VertexId a = m_.vertex(t, 0), b = m_.vertex(t, 1), c = m_.vertex(t, 2),
                   d = m_.vertex(t, 3);
    if (d == kGhost) {
      // The kernel's rule: strictly beyond the hull face, or in its plane and in conflict with
      // the real tet across it (the limit of spheres through the face receding outwards).
      const Sign s = geom::orient3d(pt(a), pt(b), pt(c), p);
      if (s != Sign::Zero) return s == Sign::Positive;
      const FaceId adj = m_.adjacent(t, 3);
      return adj != kNone && conflict(adj >> 2, p, pid);
    }
    return geom::insphere_sos(pt(a), pt(b), pt(c), pt(d), p, a, b, c, d, pid) == Sign::Positive;
  }
  double max_volume_of(TetId t) const;
  /// Badness of live tet t: > 1 means bad.
  double badness(TetId t, double* ratio_out = nullptr) const;
  double tet_floor(TetId t) const;
  /// The spacing a point splitting the element with vertices vs inherits.
  double point_spacing(std::initializer_list<VertexId> vs, std::int32_t region) const;
  double point_floor(std::initializer_list<VertexId> vs, std::int32_t region) const;
  /// p lies strictly inside the diametral sphere of subsegment s (on it too when `closed`:
  /// a split point on the sphere, e.g. on the subsegment itself, splits the subsegment).
  bool seg_encroached_by(std::uint64_t s, const double* p, bool closed = false) const {
    const double* a = pt(key_lo(s));
    const double* b = pt(key_hi(s));
    const Vec3 pa = geom::sub(a, p), pb = geom::sub(b, p);
    const double d = geom::dot(pa, pb);
    return closed ? d <= 0 : d < 0;
  }
  bool tri_encroached_by(std::uint32_t ti, const double* p) const {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
    const geom::Sphere s = geom::diametral_sphere(pt(v[0]), pt(v[1]), pt(v[2]));
    const Vec3 d = geom::sub(p, s.center.data());
    return geom::norm2(d) < s.radius * s.radius * (1 - 1e-12);
  }

  // --- the surface record (each facet its own 2D triangulation) ------------------------------
  /// Records triangle ti (vertices v[0..2]) at its three edges in its facet (edge_tris_).
  void link_edges(const VertexId* v, std::uint32_t facet, std::uint32_t ti);
  std::uint32_t add_triangle(VertexId u, VertexId v, VertexId w, std::uint32_t facet,
                             std::array<std::int32_t, 2> sides);
  void kill_triangle(std::uint32_t ti);
  /// The other triangle of ti's facet at its edge (u,v), or kNone.
  std::uint32_t tri_neighbor(std::uint32_t ti, VertexId u, VertexId v) const;
  /// p strictly inside the circumcircle of ti, in its facet's projection.
  bool in_circumcircle(std::uint32_t ti, const double* p) const;
  /// p exactly on the circumcircle of ti, in its facet's projection.
  bool on_circumcircle(std::uint32_t ti, const double* p) const;
  /// A tet on either side of ti conflicts with p (SoS, as the cavity decides): a cocircular
  /// triangle joins the facet's cavity exactly when the tetrahedralization's cavity takes it.
  bool conflicts_across(std::uint32_t ti, const double* p) const;
  /// The triangles of `facet` replaced by inserting p: the seeds and every triangle reached
  /// from them without crossing a subsegment whose circumcircle holds p (appended to `out`).
  void facet_cavity(const double* p, const std::vector<std::uint32_t>& seeds,
                    std::vector<std::uint32_t>& out) const;
  void mark_missing(std::uint32_t ti);
  void mark_segment_missing(std::uint64_t s);

  // --- operations ----------------------------------------------------------------------------
  /// What a search does at face f of tet t.
  enum class Step { Skip, Cross, Stop };
  /// Depth-first search from `start` over live tets: each tet taken is passed to stop_at (true
  /// ends the search there), then each of its faces to at_face (Cross: go to the neighbour
  /// unless already reached; Stop: end the search at this tet). Returns the tet the search
  /// ended at, or kNone. `reached`, when given, receives every tet reached, start first.
  template <class StopAt, class AtFace>
  TetId search(TetId start, StopAt stop_at, AtFace at_face,
               std::vector<TetId>* reached = nullptr) const;
  TetId find_edge_tet(VertexId a, VertexId b) const;
  /// A live tet with the three vertices of surface triangle ti, or kNone.
  TetId find_triangle_tet(std::uint32_t ti) const;
  /// The two sides of surface triangle ti in the mesh: the face of find_triangle_tet(ti) that
  /// it is, and the face across (kNone when there is none); both kNone when ti is no face.
  std::array<FaceId, 2> triangle_faces(std::uint32_t ti) const;
  /// Walk in ti's facet (projected on its dominant plane) towards p. Returns the triangle
  /// whose closure holds p, or kNone with *crossed = the subsegment the walk would cross.
  std::uint32_t facet_walk(std::uint32_t ti, const double* p, std::uint64_t* crossed) const;
  /// Walk from tet t towards p. `free`: across any face, stopping at the hull (the tet there
  /// is returned); else not across surface faces (kNone with *hit = the face that stopped it).
  TetId walk(TetId t, const double* p, bool free, FaceId* hit) const;
  /// A live tet near surface triangle ti (one of its vertices' tets).
  TetId tet_near(std::uint32_t ti) const;
  /// The cavity of p from `start`. `forced` tets join it whatever their insphere test says:
  /// the tets around a subsegment being split, the tets on both sides of the subfacets being
  /// replaced (a rounded split point can fall outside a huge circumsphere through the edge).
  /// removed_keys_ must hold the keys of the subfacets being replaced.
  void dig(const double* p, VertexId pid, TetId start, Kind kind, std::uint64_t split_seg,
           Cavity& cav, const std::vector<TetId>& forced);
  VertexId commit(const double* p, Kind kind, const Cavity& cav,
                  const std::vector<std::uint32_t>& removed, std::uint64_t split_seg,
                  double floor_h, std::int32_t apex);
  /// Tets on both sides of the replaced subfacets that are faces now (appended to forced).
  void force_replaced(const std::vector<std::uint32_t>& removed, std::vector<TetId>& forced);
  void set_removed_keys(const std::vector<std::uint32_t>& removed);
  bool in_removed(FaceId f) const {
    return !removed_keys_.empty() &&
           std::binary_search(removed_keys_.begin(), removed_keys_.end(), face_key(f));
  }

  /// Results of split attempts: a point was inserted, or not (with a reason).
  /// `sliver`: the tet meets the bounds but is a sliver; its circumcentre is inserted only when
  /// admissible (encroaches nothing, crosses nothing, clears the floor), else nothing happens.
  bool split_tet(TetId t, std::string* why, bool sliver = false);
  double min_dihedral_of(TetId t) const {
    return geom::tet_min_dihedral(pt(m_.vertex(t, 0)), pt(m_.vertex(t, 1)), pt(m_.vertex(t, 2)),
                                  pt(m_.vertex(t, 3)));
  }
  bool split_facet(std::uint32_t ti, double floor, int depth, std::string* why);
  bool split_segment(std::uint64_t s, double floor, int depth, std::string* why);

  void push_tet(TetId t);
  void push_new_tets();
  /// Regions again over the tets made while the surface was incomplete (flood fill bounded by
  /// surface faces; labels from the clean tets around and the sides of surface triangles).
  void relabel();
  std::string angle_note(const double* p) const;
  /// The result's invariant, checked before the outside goes (crossing mode): two tets of
  /// different regions (the outside and ghosts included) meet only across surface faces, and
  /// no surface triangle is lost. False records the reason (refinement then starts over).
  bool regions_bounded_by_surface();
  void finish();

  MeshResult& r_;
  TetMesh& m_;
  const RefineOptions& opt_;
  RefineStats& st_;
  bool crossing_ = true;
  bool full_ = false;  ///< the outside tets are present (the full tetrahedralization)
  TetMesh* handed_ = nullptr;  ///< the full tetrahedralization from mesh(), or null

  TriangleIndex tri_index_;
  /// Per vertex: the other ends of its live subsegments (kNone for none), or kManyEnds twice
  /// once it has had more than two (an input corner): then seg_index_ answers.
  std::vector<std::array<VertexId, 2>> seg_ends_;
  static constexpr VertexId kManyEnds = 0xFFFFFFFDu;
  std::vector<std::uint8_t> tri_dead_;
  std::vector<std::uint8_t> tri_missing_;  ///< alive but not a face of the tetrahedralization
  /// Per triangle: the region on the side where a tet lists it in the triangle's own cyclic
  /// order ([0]) and on the other side ([1]).
  std::vector<std::array<std::int32_t, 2>> tri_side_;
  EdgeFacetIndex edge_tris_;  ///< (edge, facet) -> the facet's triangles there
  std::vector<int> facet_axis_;  ///< per facet: the coordinate dropped by its projection
  EdgeIndex seg_index_;
  std::vector<std::uint8_t> seg_dead_;
  std::vector<std::uint8_t> seg_missing_;
  std::vector<std::vector<std::uint32_t>> seg_facets_;  ///< per subsegment: facets around it
  std::size_t pending_missing_ = 0;  ///< alive triangles and subsegments that are lost
  std::vector<std::uint32_t> miss_queue_;
  /// Per slot: kDirty, the region was inherited while something was lost; kGood, push_tet()
  /// found the tet good and its badness depends on its vertices only (finish() skips it).
  std::vector<std::uint8_t> tet_bits_;
  static constexpr std::uint8_t kDirty = 1, kGood = 2;
  /// Per slot: how many times its tet was deleted (QueueItem).
  std::vector<std::uint32_t> tet_gen_;
  std::vector<TetId> dirty_list_;
  bool failed_ = false;
  void fail(const std::string& reason) {
    if (!failed_) st_.restart_reason = reason;
    failed_ = true;
  }
  std::vector<int> facet_marker_;    ///< marker per facet index
  std::vector<double> h_;            ///< per vertex: inherited initial local spacing
  std::vector<std::int32_t> apex_;   ///< per vertex: small angle within whose reach it lies, or -1
  /// Per vertex: the target edge length (RefineOptions::vertex_size; +inf where none), new
  /// vertices interpolate it from the element they split (next_size_).
  std::vector<double> size_;
  bool sized_ = false;
  /// badness() depends on more than the tet's vertices: volume bounds or size targets.
  bool badness_needs_region_ = true;
  double next_size_ = std::numeric_limits<double>::infinity();
  /// Inverse-distance interpolation of the sizes of `vs` at p (+inf when none has one).
  double size_at(const double* p, std::initializer_list<VertexId> vs) const {
    if (!sized_) return std::numeric_limits<double>::infinity();
    double w = 0, sum = 0;
    for (VertexId v : vs) {
      if (!std::isfinite(size_[v])) continue;
      const double d = geom::distance(p, pt(v));
      if (d == 0) return size_[v];
      w += 1 / d;
      sum += size_[v] / d;
    }
    return w > 0 ? sum / w : std::numeric_limits<double>::infinity();
  }
  std::vector<double> input_angle_;  ///< per vertex: smallest input angle (initial vertices)
  /// Small input angles (below kSmallAngle), for the reports: between two subsegments at a
  /// vertex (a == b) or between two facets along an edge (a, b).
  struct SmallAngle {
    VertexId a, b;  ///< the apex vertex (a == b) or the edge along which two facets meet
    double degrees;
    double reach;  ///< distance from the apex within which the angle governs the spacing
  };
  /// Distance from p to the apex of a small angle (its vertex, or its edge).
  double apex_distance(const SmallAngle& sa, const double* p) const;
  /// The small angle near p that one of the vertices vs is tagged with, or -1.
  std::int32_t apex_near(const double* p, std::initializer_list<VertexId> vs) const;
  std::vector<SmallAngle> small_angles_;
  std::unordered_map<std::int32_t, double> region_max_volume_;
  std::size_t initial_vertices_ = 0;

  std::priority_queue<QueueItem> tets_;
  std::priority_queue<QueueItem> slivers_;  ///< good tets below the sliver angle, worst first
  /// Encroached subsegments (with the encroaching vertex) and subfacets. `level` counts
  /// deferrals: a split blocked by another subfacet queues that one first and itself again,
  /// one level up, at most kMaxDeferrals times, so blocked chains resolve without cycling.
  struct SegItem {
    std::uint64_t key;
    VertexId v;
    int level;
  };
  struct TriItem {
    std::uint32_t ti;
    int level;
  };
  std::vector<SegItem> seg_queue_;
  std::vector<TriItem> tri_queue_;
  int level_ = 0;  ///< level of the queue item being served
  void defer_facet(std::uint32_t ti) {
    if (ti != kNone && level_ < kMaxDeferrals) tri_queue_.push_back({ti, level_ + 1});
  }
  std::vector<TetId> new_tets_;
  std::vector<Key3> removed_keys_;
  // Scratch buffers of dig(), kept to avoid reallocating per insertion.
  /// Per vertex: the stamp of the last cavity whose boundary holds it (dig()).
  std::vector<std::uint32_t> vstamp_;
  std::uint32_t stamp_ = 0;
  std::vector<EdgeUse> scratch_uses_;
  std::vector<TetId> scratch_outside_;  ///< tets flagged kTetNoConflict by dig()
  std::vector<std::uint64_t> scratch_fan_edges_;
  /// Buffers of one split, kept between splits; splits nest (a split may split what its point
  /// encroaches), so there is one set per depth, leased for the duration of a split.
  struct SplitScratch {
    Cavity cav;
    std::vector<std::uint32_t> removed, seeds;
    std::vector<TetId> forced;
  };
  std::vector<std::unique_ptr<SplitScratch>> split_scratch_;
  std::size_t split_depth_ = 0;
  struct ScratchLease {
    Refiner& r;
    SplitScratch& s;
    explicit ScratchLease(Refiner& refiner) : r(refiner), s(refiner.acquire_scratch()) {}
    ScratchLease(const ScratchLease&) = delete;
    ScratchLease& operator=(const ScratchLease&) = delete;
    ~ScratchLease() { --r.split_depth_; }
  };
  SplitScratch& acquire_scratch() {
    if (split_depth_ == split_scratch_.size())
      split_scratch_.push_back(std::make_unique<SplitScratch>());
    SplitScratch& s = *split_scratch_[split_depth_++];
    s.cav.reset();
    s.removed.clear();
    s.seeds.clear();
    s.forced.clear();
    return s;
  }
  // Scratch buffers of commit() (which does not nest).
  /// A tet of the star: a boundary face of the cavity with the point in place of the vertex
  /// across it.
  struct NewTet {
    std::array<VertexId, 4> v;
    int f;
    FaceId outside;
    std::int32_t region;
    bool marked;  ///< the boundary face was a surface face
  };
  std::vector<NewTet> commit_new_tets_;
  std::vector<std::uint32_t> commit_lost_, commit_new_tris_;
  std::vector<FanEdge> commit_fan_;
  std::vector<std::pair<Key3, std::uint32_t>> commit_new_keys_;
  std::vector<std::uint8_t> commit_key_found_;
  std::vector<Key3> commit_replaced_;
  /// Scratch table pairing faces by an edge key (dig() and commit()): open addressing,
  /// cleared for each use; count == 0 marks an empty slot.
  struct PairSlot {
    std::uint64_t key;
    FaceId face;
    std::uint32_t count;
  };
  std::vector<PairSlot> pair_table_;
  int pair_shift_ = 64;
  /// Clears the table for up to n distinct keys (load at most 1/2).
  void pair_reset(std::size_t n) {
    const std::size_t cap = std::bit_ceil(std::max<std::size_t>(16, 2 * n));
    pair_table_.assign(cap, PairSlot{0, kNone, 0});
    pair_shift_ = 64 - std::countr_zero(cap);
  }
  /// The slot of key k: the one holding it, or the empty one where it goes.
  PairSlot& pair_slot(std::uint64_t k) {
    const std::size_t mask = pair_table_.size() - 1;
    for (auto i = static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> pair_shift_);;
         i = (i + 1) & mask) {
      PairSlot& sl = pair_table_[i];
      if (sl.count == 0 || sl.key == k) return sl;
    }
  }
  /// The boundary of cav is a closed manifold: every edge of its boundary faces is on exactly
  /// two of them, or on one when it is in the sorted `fan_edges` (the rim of the open faces).
  /// `counted`: the table holds the edge counts already (count_boundary_edges).
  bool star_is_closed_manifold(const Cavity& cav, const std::vector<std::uint64_t>& fan_edges,
                               bool counted);
  /// The pairing table := the edges of cav's boundary faces with their numbers of faces.
  void count_boundary_edges(const Cavity& cav);
  // Scratch buffers of search() (searches do not nest).
  mutable std::vector<TetId> search_stack_, search_seen_;
  /// Why the split of a bad tet failed, by its sorted vertices: an index into reason_texts_.
  refine_detail::TetIndex reasons_;
  std::vector<std::string> reason_texts_;
  std::size_t inserted_ = 0;
  static constexpr std::size_t kNoBudget = ~std::size_t{0};
  std::size_t sliver_budget_ = kNoBudget;
};

// --- setup ---------------------------------------------------------------------------------

void Refiner::build_maps() {
  const std::size_t nt = r_.surface_facet.size();
  tri_dead_.assign(nt, 0);
  tri_index_.reserve(nt + nt / 2);  // room to grow; the slots are written when reserved
  std::uint32_t max_facet = 0;
  for (std::uint32_t i = 0; i < nt; ++i) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(i)];
    tri_index_.emplace(tri_key(v[0], v[1], v[2]), i);
    max_facet = std::max(max_facet, r_.surface_facet[i] + 1);
  }
  facet_marker_.assign(max_facet, kNoFaceMarker);
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      if (!is_surface(fid)) continue;
      const std::uint32_t facet = face_facet(fid);
      if (facet != kNone) facet_marker_[facet] = r_.face_marker[fid];
    }
  }
  // Feature edges implied by the surface: an edge of other than two surface triangles, or of
  // two triangles of different facets, is a polygon edge of the input and must stay an edge.
  // (MeshResult::segments lists the conforming surface's feature edges; this adds any it does
  // not list, so refinement never flips an input edge away.)
  {
    // Every (edge, facet) use by a surface triangle, sorted by edge: a run of other than two
    // uses, or of two facets, is a feature edge.
    std::vector<std::pair<std::uint64_t, std::uint32_t>> uses;
    uses.reserve(3 * nt);
    for (std::uint32_t i = 0; i < nt; ++i) {
      const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(i)];
      for (int k = 0; k < 3; ++k)
        uses.push_back({edge_key(v[k], v[(k + 1) % 3]), r_.surface_facet[i]});
    }
    std::sort(uses.begin(), uses.end());
    std::vector<std::uint64_t> listed;
    for (std::size_t i = 0; i + 1 < r_.segments.size(); i += 2)
      listed.push_back(edge_key(r_.segments[i], r_.segments[i + 1]));
    std::sort(listed.begin(), listed.end());
    std::vector<std::uint64_t> extra;  // increasing, as the runs are
    for (std::size_t i = 0; i < uses.size();) {
      std::size_t j = i + 1;
      while (j < uses.size() && uses[j].first == uses[i].first) ++j;
      const bool two_of_one_facet = j - i == 2 && uses[i].second == uses[i + 1].second;
      if (!two_of_one_facet && !std::binary_search(listed.begin(), listed.end(), uses[i].first))
        extra.push_back(uses[i].first);
      i = j;
    }
    for (std::uint64_t k : extra) r_.segments.insert(r_.segments.end(), {key_lo(k), key_hi(k)});
  }
  const std::size_t ns = r_.segments.size() / 2;
  seg_dead_.assign(ns, 0);
  seg_missing_.assign(ns, 0);
  seg_ends_.assign(m_.num_vertices(), {kNone, kNone});
  seg_index_.reserve(ns + ns / 2);
  for (std::uint32_t i = 0; i < ns; ++i) {
    const VertexId a = r_.segments[2 * i], b = r_.segments[2 * i + 1];
    if (seg_index_.try_emplace(edge_key(a, b), i).second) link_segment_ends(a, b);
  }
  if (opt_.region_max_volume)
    for (const RegionSummary& g : r_.regions)
      if (g.max_volume > 0) region_max_volume_[g.id] = g.max_volume;
}

void Refiner::compute_floors() {
  const std::size_t n = m_.num_vertices();
  // Squared lengths first, one square root per vertex at the end (the root is monotone, so
  // the minimum is the same).
  h_.assign(n, std::numeric_limits<double>::infinity());
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t)) continue;
    for (const auto& e : geom::kTetEdges) {
      const VertexId a = m_.vertex(t, e[0]), b = m_.vertex(t, e[1]);
      const double d2 = geom::norm2(geom::sub(pt(a), pt(b)));
      h_[a] = std::min(h_[a], d2);
      h_[b] = std::min(h_[b], d2);
    }
  }
  for (double& h : h_) h = std::isfinite(h) ? std::sqrt(h) : 0;
}

/// Smallest angle between input features at each initial vertex: between two subsegments
/// incident to it, and between two surface triangles of different facets sharing an edge at it
/// (the angle between their half-planes). Angles below kSmallAngle are listed for the reports,
/// and their apexes tagged for the size floor (apex_).
void Refiner::compute_input_angles() {
  const std::size_t n = m_.num_vertices();
  input_angle_.assign(n, 180.0);
  apex_.assign(n, -1);
  // An apex is tagged with the small angle of the longest reach among those at it.
  auto tag_apex = [&](VertexId v, double reach) {
    const std::int32_t k = apex_[v];
    if (k < 0 || small_angles_[static_cast<std::size_t>(k)].reach < reach)
      apex_[v] = static_cast<std::int32_t>(small_angles_.size());
  };
  std::vector<std::vector<VertexId>> seg_nb(n);
  for (std::size_t i = 0; i + 1 < r_.segments.size(); i += 2) {
    seg_nb[r_.segments[i]].push_back(r_.segments[i + 1]);
    seg_nb[r_.segments[i + 1]].push_back(r_.segments[i]);
  }
  for (VertexId v = 0; v < n; ++v) {
    const auto& nb = seg_nb[v];
    for (std::size_t i = 0; i < nb.size(); ++i)
      for (std::size_t j = i + 1; j < nb.size(); ++j) {
        const Vec3 a = geom::sub(pt(nb[i]), pt(v)), b = geom::sub(pt(nb[j]), pt(v));
        const double c = geom::dot(a, b) / (geom::norm(a) * geom::norm(b));
        const double ang = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
        input_angle_[v] = std::min(input_angle_[v], ang);
        if (ang < kSmallAngle) {
          const double reach = std::min(geom::norm(a), geom::norm(b));
          tag_apex(v, reach);
          small_angles_.push_back({v, v, ang, reach});
        }
      }
  }
  // Facet pairs along surface edges: edge -> (triangle, apex) list.
  std::unordered_map<std::uint64_t, std::vector<std::pair<std::uint32_t, VertexId>>> edges;
  for (std::uint32_t i = 0; i < r_.surface_facet.size(); ++i) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(i)];
    for (int k = 0; k < 3; ++k)
      edges[edge_key(v[k], v[(k + 1) % 3])].push_back({i, v[(k + 2) % 3]});
  }
  for (const auto& [key, list] : edges) {
    for (std::size_t i = 0; i < list.size(); ++i)
      for (std::size_t j = i + 1; j < list.size(); ++j) {
        if (r_.surface_facet[list[i].first] == r_.surface_facet[list[j].first]) continue;
        const VertexId a = key_lo(key), b = key_hi(key);
        const Vec3 e = geom::sub(pt(b), pt(a));
        const double ee = geom::dot(e, e);
        Vec3 u = geom::sub(pt(list[i].second), pt(a)), w = geom::sub(pt(list[j].second), pt(a));
        u = geom::sub(u, geom::scale(e, geom::dot(u, e) / ee));
        w = geom::sub(w, geom::scale(e, geom::dot(w, e) / ee));
        const double c = geom::dot(u, w) / (geom::norm(u) * geom::norm(w));
        const double ang = std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
        input_angle_[a] = std::min(input_angle_[a], ang);
        input_angle_[b] = std::min(input_angle_[b], ang);
        if (ang < kSmallAngle) {
          const double reach = std::sqrt(ee);
          tag_apex(a, reach);
          tag_apex(b, reach);
          small_angles_.push_back({a, b, ang, reach});
        }
      }
  }
}

bool Refiner::take_full_triangulation(TetMesh& f) {
  const std::size_t slots = f.num_tet_slots();
  if (slots == 0 || !f.free_tets.empty() || f.tet_region.size() != slots ||
      f.tet_vertices.size() != 4 * slots || f.tet_adjacent.size() != 4 * slots ||
      f.coords != m_.coords)
    return false;
  const std::size_t n = m_.num_tet_slots();
  TetId next = 0;
  while (next < n && m_.is_deleted(next)) ++next;
  for (TetId t = 0; t < slots; ++t) {
    if (f.is_deleted(t)) return false;
    const std::int32_t region = f.tet_region[t];
    if (f.is_ghost(t)) {
      if (region != kOutsideRegion) return false;
      continue;
    }
    if (region == kOutsideRegion) continue;
    if (next >= n || region != m_.tet_region[next]) return false;
    for (int i = 0; i < 4; ++i)
      if (f.vertex(t, i) != m_.vertex(next, i)) return false;
    ++next;
    while (next < n && m_.is_deleted(next)) ++next;
  }
  if (next != n) return false;  // a domain tet is missing
  r_.mesh = std::move(f);
  f = TetMesh{};
  r_.face_marker.assign(4 * m_.num_tet_slots(), kNoFaceMarker);
  return true;
}

bool Refiner::build_full_triangulation() {
  if (handed_ != nullptr && handed_->num_tet_slots() != 0) {
    st_.handed_over = take_full_triangulation(*handed_);
    if (st_.handed_over) return true;
  }
  DelaunayResult dr;
  try {
    dr = delaunay(std::span<const double>(m_.coords));
  } catch (const std::exception&) {
    return false;
  }
  if (dr.stats.num_duplicates != 0) return false;
  TetMesh& f = dr.mesh;
  std::unordered_map<std::array<VertexId, 4>, std::int32_t, TetKeyHash> region_of;
  region_of.reserve(2 * m_.num_live_tets());
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t)) continue;
    std::array<VertexId, 4> k{m_.vertex(t, 0), m_.vertex(t, 1), m_.vertex(t, 2), m_.vertex(t, 3)};
    std::sort(k.begin(), k.end());
    region_of.emplace(k, m_.tet_region[t]);
  }
  f.tet_region.assign(f.num_tet_slots(), kOutsideRegion);
  std::size_t matched = 0;
  for (TetId t = 0; t < f.num_tet_slots(); ++t) {
    if (f.is_deleted(t) || f.is_ghost(t)) continue;
    std::array<VertexId, 4> k{f.vertex(t, 0), f.vertex(t, 1), f.vertex(t, 2), f.vertex(t, 3)};
    std::sort(k.begin(), k.end());
    const auto it = region_of.find(k);
    if (it == region_of.end()) continue;
    f.tet_region[t] = it->second;
    ++matched;
  }
  if (matched != region_of.size()) return false;
  // The ghost tets closing the hull stay (tagged outside), so points on the hull, or beyond it
  // by rounding, are inserted like any other.
  f.compact();
  r_.mesh = std::move(dr.mesh);
  r_.face_marker.assign(4 * m_.num_tet_slots(), kNoFaceMarker);
  return true;
}

void Refiner::build_surface() {
  const std::size_t nt = r_.surface_facet.size();
  tri_missing_.assign(nt, 0);
  tri_side_.assign(nt, {kOutsideRegion, kOutsideRegion});
  edge_tris_.clear();
  edge_tris_.reserve(2 * nt);  // about 3nt/2 (edge, facet) pairs
  std::vector<Vec3> normal(facet_marker_.size(), Vec3{0, 0, 0});
  for (std::uint32_t i = 0; i < nt; ++i) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(i)];
    const std::uint32_t facet = r_.surface_facet[i];
    normal[facet] = geom::add(normal[facet], geom::cross(geom::sub(pt(v[1]), pt(v[0])),
                                                         geom::sub(pt(v[2]), pt(v[0]))));
    link_edges(v, facet, i);
  }
  facet_axis_.assign(normal.size(), 2);
  for (std::size_t f = 0; f < normal.size(); ++f) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
      if (std::fabs(normal[f][i]) > std::fabs(normal[f][k])) k = i;
    facet_axis_[f] = k;
  }
  // Face markers of every tet face, and the regions on the sides of every surface triangle.
  // A face between two tets is looked up once, from the tet of the smaller slot. Most faces
  // are no surface triangle; a per-vertex mask of the (hashed) vertices sharing a surface
  // triangle with it tells most of them without the index (it never misses a triangle). On
  // the full tetrahedralization every marker is unset already, so such faces are not written.
  const std::size_t nv = m_.num_vertices();
  std::vector<std::uint64_t> tri_nb(nv, 0);
  auto bit = [](VertexId v) { return std::uint64_t{1} << ((v * 0x9E3779B97F4A7C15ull) >> 58); };
  for (std::uint32_t i = 0; i < nt; ++i) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(i)];
    for (int k = 0; k < 3; ++k) tri_nb[v[k]] |= bit(v[(k + 1) % 3]) | bit(v[(k + 2) % 3]);
  }
  auto may_be_triangle = [&](FaceId fid) {
    const TetId t = fid >> 2;
    const auto& fv = kFaceVertex[fid & 3];
    const VertexId x = m_.vertex(t, fv[0]), y = m_.vertex(t, fv[1]), z = m_.vertex(t, fv[2]);
    if (x >= nv || y >= nv || z >= nv) return false;  // a ghost's face
    return (tri_nb[x] & bit(y)) && (tri_nb[x] & bit(z)) && (tri_nb[y] & bit(z));
  };
  const bool unmarked = full_;
  std::vector<std::uint8_t> found(nt, 0);
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      const FaceId adj = m_.adjacent(t, f);
      if (adj != kNone && (adj >> 2) < t) continue;
      const bool may = may_be_triangle(fid);
      if (!may && unmarked) continue;
      const std::uint32_t ti = may ? face_triangle(fid) : kNone;
      const int marker = ti == kNone ? kNoFaceMarker : facet_marker_[r_.surface_facet[ti]];
      r_.face_marker[fid] = marker;
      if (adj != kNone) r_.face_marker[adj] = marker;
      if (ti == kNone) continue;
      tri_side_[ti][face_side(fid, ti)] = m_.tet_region[t];
      if (adj != kNone) tri_side_[ti][face_side(adj, ti)] = m_.tet_region[adj >> 2];
      found[ti] = 1;
    }
  }
  for (std::uint32_t i = 0; i < nt; ++i)
    if (!found[i]) mark_missing(i);
  // Facets around each subsegment.
  seg_facets_.assign(r_.segments.size() / 2, {});
  for (std::uint32_t i = 0; i < nt; ++i) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(i)];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t* it = seg_index_.find(edge_key(v[k], v[(k + 1) % 3]));
      if (!it) continue;
      auto& list = seg_facets_[*it];
      if (std::find(list.begin(), list.end(), r_.surface_facet[i]) == list.end())
        list.push_back(r_.surface_facet[i]);
    }
  }
}

void Refiner::reserve_growth() {
  // Reserved memory that is never used is never touched either (it costs address space, not
  // pages), so the estimate errs on the large side: four times the start, but at most 8 Mi tet
  // slots (about 0.5 GiB) and 2 Mi vertices more, so that a large input does not reserve
  // gigabytes of address space (which `ulimit -v` or strict overcommit would refuse); beyond the
  // estimate the arrays double as usual.
  auto grown = [](std::size_t n, std::size_t most_extra) {
    return n + std::min(3 * n, most_extra);
  };
  const std::size_t slots = grown(m_.num_tet_slots(), std::size_t{8} << 20) + 4096;
  m_.tet_vertices.reserve(4 * slots);
  m_.tet_adjacent.reserve(4 * slots);
  m_.tet_flags.reserve(slots);
  m_.tet_region.reserve(slots);
  r_.face_marker.reserve(4 * slots);
  tet_bits_.reserve(slots);
  tet_gen_.reserve(slots);
  const std::size_t verts = grown(m_.num_vertices(), std::size_t{2} << 20) + 1024;
  m_.coords.reserve(3 * verts);
  m_.vertex_tet.reserve(verts);
  h_.reserve(verts);
  apex_.reserve(verts);
  size_.reserve(verts);
  input_angle_.reserve(verts);
  seg_ends_.reserve(verts);
  std::vector<QueueItem> queue;
  queue.reserve(slots / 2);
  tets_ = std::priority_queue<QueueItem>(std::less<QueueItem>(), std::move(queue));
}

double Refiner::max_volume_of(TetId t) const {
  double mv = opt_.max_volume > 0 ? opt_.max_volume : -1;
  if (!region_max_volume_.empty() && !m_.tet_region.empty()) {
    auto it = region_max_volume_.find(m_.tet_region[t]);
    if (it != region_max_volume_.end() && (mv < 0 || it->second < mv)) mv = it->second;
  }
  return mv;
}

double Refiner::badness(TetId t, double* ratio_out) const {
  const double *a = pt(m_.vertex(t, 0)), *b = pt(m_.vertex(t, 1)), *c = pt(m_.vertex(t, 2)),
               *d = pt(m_.vertex(t, 3));
  double bad = 0;
  const double ratio = geom::tet_radius_edge_ratio(a, b, c, d);
  if (ratio_out) *ratio_out = ratio;
  if (opt_.radius_edge_bound > 0) bad = ratio / opt_.radius_edge_bound;
  const double mv = max_volume_of(t);
  if (mv > 0) bad = std::max(bad, geom::tet_signed_volume(a, b, c, d) / mv);
  if (sized_) {
    // Longest edge against the mean target size of the tet's vertices.
    double sum = 0;
    int n = 0;
    for (int i = 0; i < 4; ++i) {
      const double sz = size_[m_.vertex(t, i)];
      if (std::isfinite(sz)) sum += sz, ++n;
    }
    if (n > 0) {
      double longest = 0;
      const double* q[4] = {a, b, c, d};
      for (const auto& e : geom::kTetEdges)
        longest = std::max(longest, geom::distance(q[e[0]], q[e[1]]));
      bad = std::max(bad, longest / (sum / n));
    }
  }
  return bad;
}

/// The largest inherited spacing of a set of vertices, capped by the edge of a regular tet of
/// the region's volume bound and by the size targets.
double Refiner::point_spacing(std::initializer_list<VertexId> vs, std::int32_t region) const {
  double h = 0;
  for (VertexId v : vs) h = std::max(h, h_[v]);
  if (sized_) {
    double sz = std::numeric_limits<double>::infinity();
    for (VertexId v : vs) sz = std::min(sz, size_[v]);
    if (std::isfinite(sz)) h = std::min(h, sz);
  }
  double mv = opt_.max_volume > 0 ? opt_.max_volume : -1;
  auto it = region_max_volume_.find(region);
  if (it != region_max_volume_.end() && (mv < 0 || it->second < mv)) mv = it->second;
  if (mv > 0) h = std::min(h, std::cbrt(6.0 * std::sqrt(2.0) * mv));
  return h;
}

/// The size floor near a set of vertices: a fraction of their spacing, a larger one when one of
/// them lies near a small input angle. A fixed positive function of the initial mesh and the
/// options, so the packing argument bounds the number of points.
double Refiner::point_floor(std::initializer_list<VertexId> vs, std::int32_t region) const {
  bool apex = false;
  for (VertexId v : vs) apex = apex || apex_[v] >= 0;
  return (apex ? kApexFloorFraction : kFloorFraction) * point_spacing(vs, region);
}

double Refiner::apex_distance(const SmallAngle& sa, const double* p) const {
  const Vec3 ab = geom::sub(pt(sa.b), pt(sa.a)), ap = geom::sub(p, pt(sa.a));
  const double l2 = geom::norm2(ab);
  const double t = l2 > 0 ? std::clamp(geom::dot(ap, ab) / l2, 0.0, 1.0) : 0.0;
  return geom::norm(geom::sub(ap, geom::scale(ab, t)));
}

std::int32_t Refiner::apex_near(const double* p, std::initializer_list<VertexId> vs) const {
  for (VertexId v : vs) {
    const std::int32_t k = apex_[v];
    if (k >= 0) {
      const SmallAngle& sa = small_angles_[static_cast<std::size_t>(k)];
      if (apex_distance(sa, p) <= sa.reach) return k;
    }
  }
  return -1;
}

double Refiner::tet_floor(TetId t) const {
  const std::int32_t region = m_.tet_region.empty() ? 0 : m_.tet_region[t];
  return point_floor({m_.vertex(t, 0), m_.vertex(t, 1), m_.vertex(t, 2), m_.vertex(t, 3)}, region);
}

// --- the surface record ------------------------------------------------------------------------

void Refiner::link_edges(const VertexId* v, std::uint32_t facet, std::uint32_t ti) {
  for (int k = 0; k < 3; ++k) {
    std::array<std::uint32_t, 2>& at =
        *edge_tris_.try_emplace(EdgeFacetKey{edge_key(v[k], v[(k + 1) % 3]), facet},
                                {kNone, kNone})
             .first;
    if (at[0] == kNone)
      at[0] = ti;
    else if (at[1] == kNone)
      at[1] = ti;
    else
      throw std::logic_error("refine: a facet's triangulation has an edge of three triangles");
  }
}

std::uint32_t Refiner::add_triangle(VertexId u, VertexId v, VertexId w, std::uint32_t facet,
                                    std::array<std::int32_t, 2> sides) {
  const auto ti = static_cast<std::uint32_t>(r_.surface_facet.size());
  r_.surface_triangles.insert(r_.surface_triangles.end(), {u, v, w});
  r_.surface_facet.push_back(facet);
  tri_dead_.push_back(0);
  tri_missing_.push_back(0);
  tri_side_.push_back(sides);
  tri_index_.emplace(tri_key(u, v, w), ti);
  const VertexId vs[3] = {u, v, w};
  link_edges(vs, facet, ti);
  return ti;
}

void Refiner::kill_triangle(std::uint32_t ti) {
  if (tri_dead_[ti]) return;
  tri_dead_[ti] = 1;
  if (tri_missing_[ti]) {
    tri_missing_[ti] = 0;
    --pending_missing_;
  }
  const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
  tri_index_.erase(tri_key(v[0], v[1], v[2]));
  const std::uint32_t facet = r_.surface_facet[ti];
  for (int k = 0; k < 3; ++k) {
    const EdgeFacetKey key{edge_key(v[k], v[(k + 1) % 3]), facet};
    std::array<std::uint32_t, 2>* at = edge_tris_.find(key);
    if (!at) continue;
    if ((*at)[0] == ti) (*at)[0] = kNone;
    if ((*at)[1] == ti) (*at)[1] = kNone;
    if ((*at)[0] == kNone && (*at)[1] == kNone) edge_tris_.erase(key);
  }
}

std::uint32_t Refiner::tri_neighbor(std::uint32_t ti, VertexId u, VertexId v) const {
  const std::array<std::uint32_t, 2>* at =
      edge_tris_.find(EdgeFacetKey{edge_key(u, v), r_.surface_facet[ti]});
  if (!at) return kNone;
  if ((*at)[0] == ti) return (*at)[1];
  if ((*at)[1] == ti) return (*at)[0];
  return kNone;
}

bool Refiner::conflicts_across(std::uint32_t ti, const double* p) const {
  if (tri_missing_[ti]) return true;
  const std::array<FaceId, 2> sides = triangle_faces(ti);
  if (sides[0] == kNone) return true;
  const VertexId pid = static_cast<VertexId>(m_.num_vertices());
  return conflict(sides[0] >> 2, p, pid) ||
         (sides[1] != kNone && conflict(sides[1] >> 2, p, pid));
}

/// The circumcircle test of a point against a surface triangle, in the triangle's plane: the
/// sign of insphere on the sphere through the triangle and a point off its plane (any sphere
/// through the circle meets the plane in it), oriented so that Positive means inside.
Sign circle_side(const double* a, const double* b, const double* c, const double* p) {
  const Vec3 n = geom::cross(geom::sub(b, a), geom::sub(c, a));
  const double len = std::sqrt(std::sqrt(geom::norm2(n)));
  if (!(len > 0)) return Sign::Zero;
  const Vec3 d = geom::add(Vec3{a[0], a[1], a[2]}, geom::scale(n, 1 / len));
  const Sign o = geom::orient3d(a, b, c, d.data());
  if (o == Sign::Zero) return Sign::Zero;
  const Sign s = geom::insphere(a, b, c, d.data(), p);
  return o == Sign::Positive ? s : static_cast<Sign>(-static_cast<int>(s));
}

bool Refiner::on_circumcircle(std::uint32_t ti, const double* p) const {
  const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
  return circle_side(pt(v[0]), pt(v[1]), pt(v[2]), p) == Sign::Zero;
}

bool Refiner::in_circumcircle(std::uint32_t ti, const double* p) const {
  const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
  return circle_side(pt(v[0]), pt(v[1]), pt(v[2]), p) == Sign::Positive;
}

void Refiner::facet_cavity(const double* p, const std::vector<std::uint32_t>& seeds,
                           std::vector<std::uint32_t>& out) const {
  const std::size_t first = out.size();
  for (std::uint32_t s : seeds)
    if (s != kNone && !tri_dead_[s] && std::find(out.begin(), out.end(), s) == out.end())
      out.push_back(s);
  for (std::size_t i = first; i < out.size(); ++i) {
    const std::uint32_t ti = out[i];
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
    for (int k = 0; k < 3; ++k) {
      const VertexId u = v[k], w = v[(k + 1) % 3];
      if (is_segment(edge_key(u, w))) continue;
      const std::uint32_t nb = tri_neighbor(ti, u, w);
      if (nb == kNone || std::find(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                                   nb) != out.end())
        continue;
      if (in_circumcircle(nb, p) || (on_circumcircle(nb, p) && conflicts_across(nb, p)))
        out.push_back(nb);
    }
  }
}

void Refiner::mark_missing(std::uint32_t ti) {
  if (tri_dead_[ti] || tri_missing_[ti]) return;
  tri_missing_[ti] = 1;
  ++pending_missing_;
  ++st_.lost_subfacets;
  miss_queue_.push_back(ti);
}

void Refiner::mark_segment_missing(std::uint64_t s) {
  const std::uint32_t* it = seg_index_.find(s);
  if (!it || seg_missing_[*it]) return;
  seg_missing_[*it] = 1;
  ++pending_missing_;
  ++st_.lost_subsegments;
  seg_queue_.push_back({s, key_lo(s), 0});
}

// --- location ----------------------------------------------------------------------------------

template <class StopAt, class AtFace>
TetId Refiner::search(TetId start, StopAt stop_at, AtFace at_face,
                      std::vector<TetId>* reached) const {
  std::vector<TetId>& stack = search_stack_;
  stack.assign(1, start);
  std::vector<TetId>& seen = reached ? *reached : search_seen_;
  seen.assign(1, start);
  m_.tet_flags[start] |= kTetMarked;
  const MarkGuard guard{m_, seen};
  while (!stack.empty()) {
    const TetId t = stack.back();
    stack.pop_back();
    if (stop_at(t)) return t;
    for (int f = 0; f < 4; ++f) {
      const Step step = at_face(t, f);
      if (step == Step::Stop) return t;
      if (step == Step::Skip) continue;
      const FaceId adj = m_.adjacent(t, f);
      if (adj == kNone) continue;
      const TetId n = adj >> 2;
      if (m_.tet_flags[n] & kTetMarked) continue;
      m_.tet_flags[n] |= kTetMarked;
      seen.push_back(n);
      stack.push_back(n);
    }
  }
  return kNone;
}

TetId Refiner::find_edge_tet(VertexId a, VertexId b) const {
  const TetId start = m_.vertex_tet[a];
  if (start == kNone || m_.is_deleted(start)) return kNone;
  auto has = [this](TetId t, VertexId v) {
    for (int i = 0; i < 4; ++i)
      if (m_.vertex(t, i) == v) return true;
    return false;
  };
  // Around a: cross the faces of tets of a that contain a.
  return search(
      start, [&](TetId t) { return has(t, b); },
      [&](TetId t, int f) {
        return has(t, a) && m_.vertex(t, f) != a ? Step::Cross : Step::Skip;
      });
}

TetId Refiner::find_triangle_tet(std::uint32_t ti) const {
  const std::uint32_t* tv = &r_.surface_triangles[3 * std::size_t(ti)];
  const VertexId a = tv[0], b = tv[1], c = tv[2];
  const TetId t0 = find_edge_tet(a, b);
  if (t0 == kNone) return kNone;
  // Around the edge ab: cross the faces that contain it.
  return search(
      t0,
      [&](TetId t) {
        for (int i = 0; i < 4; ++i)
          if (m_.vertex(t, i) == c) return true;
        return false;
      },
      [&](TetId t, int f) {
        const VertexId opp = m_.vertex(t, f);
        return opp == a || opp == b ? Step::Skip : Step::Cross;
      });
}

std::array<FaceId, 2> Refiner::triangle_faces(std::uint32_t ti) const {
  const TetId t = find_triangle_tet(ti);
  if (t == kNone) return {kNone, kNone};
  const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
  for (int f = 0; f < 4; ++f) {
    const VertexId o = m_.vertex(t, f);
    if (o != v[0] && o != v[1] && o != v[2])
      return {4 * t + static_cast<FaceId>(f), m_.adjacent(t, f)};
  }
  return {kNone, kNone};
}

std::uint32_t Refiner::facet_walk(std::uint32_t ti, const double* p, std::uint64_t* crossed) const {
  *crossed = 0;
  const int k = facet_axis_[r_.surface_facet[ti]];
  const int i0 = (k + 1) % 3, i1 = (k + 2) % 3;
  auto proj = [&](const double* q, double out[2]) {
    out[0] = q[i0];
    out[1] = q[i1];
  };
  double pp[2];
  proj(p, pp);
  std::uint32_t cur = ti;
  for (std::size_t steps = 0; steps < 100000; ++steps) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(cur)];
    double q[3][2];
    for (int j = 0; j < 3; ++j) proj(pt(v[j]), q[j]);
    const int sign = static_cast<int>(geom::orient2d(q[0], q[1], q[2]));
    if (sign == 0) return kNone;
    int out = -1;
    for (int e = 0; e < 3 && out < 0; ++e)
      if (sign * static_cast<int>(geom::orient2d(q[e], q[(e + 1) % 3], pp)) < 0) out = e;
    if (out < 0) return cur;
    const VertexId u = v[out], w = v[(out + 1) % 3];
    const std::uint64_t key = edge_key(u, w);
    if (is_segment(key)) {
      *crossed = key;
      return kNone;
    }
    const std::uint32_t nb = tri_neighbor(cur, u, w);
    if (nb == kNone) return kNone;
    cur = nb;
  }
  return kNone;
}

TetId Refiner::walk(TetId t, const double* p, bool free, FaceId* hit) const {
  *hit = kNone;
  if (m_.is_ghost(t)) {
    const FaceId in = m_.adjacent(t, 3);
    if (in == kNone) return kNone;
    t = in >> 2;
  }
  std::uint64_t seed = 0x9E3779B97F4A7C15ull ^ t;
  for (std::size_t steps = 0; steps < 1000000; ++steps) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    const int first = static_cast<int>(seed >> 62);
    int next = -1;
    for (int j = 0; j < 4 && next < 0; ++j) {
      const int f = (first + j) & 3;
      const auto& fv = kFaceVertex[f];
      if (geom::orient3d(pt(m_.vertex(t, fv[0])), pt(m_.vertex(t, fv[1])), pt(m_.vertex(t, fv[2])),
                         p) == Sign::Positive)
        next = f;
    }
    if (next < 0) return t;
    const FaceId fid = 4 * t + static_cast<FaceId>(next);
    const FaceId adj = m_.adjacent(t, next);
    if (adj == kNone || (!free && is_surface(fid))) {
      *hit = fid;
      // A free walk that leaves the hull stops at the hull face: the point lies beyond it by
      // rounding (a split point on the outer surface), inside that tet's circumsphere.
      return free && adj == kNone ? t : kNone;
    }
    if (m_.is_ghost(adj >> 2)) {
      // Beyond a hull face: its ghost is in conflict with p.
      *hit = fid;
      return free ? adj >> 2 : kNone;
    }
    t = adj >> 2;
  }
  return kNone;
}

TetId Refiner::tet_near(std::uint32_t ti) const {
  const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
  for (int k = 0; k < 3; ++k) {
    const TetId t = m_.vertex_tet[v[k]];
    if (t != kNone && t < m_.num_tet_slots() && !m_.is_deleted(t) && !m_.is_ghost(t)) return t;
  }
  return kNone;
}

void Refiner::set_removed_keys(const std::vector<std::uint32_t>& removed) {
  removed_keys_.clear();
  for (std::uint32_t ti : removed) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
    removed_keys_.push_back(tri_key(v[0], v[1], v[2]));
  }
  std::sort(removed_keys_.begin(), removed_keys_.end());
}

void Refiner::force_replaced(const std::vector<std::uint32_t>& removed,
                             std::vector<TetId>& forced) {
  if (crossing_) return;  // dig() takes no forced tets then
  for (std::uint32_t ti : removed) {
    if (tri_missing_[ti]) continue;
    for (FaceId side : triangle_faces(ti))
      if (side != kNone) forced.push_back(side >> 2);
  }
}

// --- cavity ------------------------------------------------------------------------------------

void Refiner::dig(const double* p, VertexId pid, TetId start, Kind kind, std::uint64_t split_seg,
                  Cavity& cav, const std::vector<TetId>& forced) {
  cav.reset();
  // Points on the surface may take faces of other facets with them (crossing mode); a tet
  // circumcentre never does. With crossing, the cavity is exactly the conflict region (no
  // tets forced in): whatever the rounded point leaves of the subfacets being replaced is
  // recovered like any lost subfacet, and the mesh stays Delaunay.
  const bool may_cross = crossing_ && kind != Kind::Volume;
  const std::vector<TetId> none;
  const std::vector<TetId>& joined = may_cross ? none : forced;
  const bool start_forced = std::find(joined.begin(), joined.end(), start) != joined.end();
  if (may_cross && !conflict(start, p, pid)) {
    // The tet at the subsegment or subfacet need not hold the rounded point: locate it.
    FaceId hit = kNone;
    const TetId at = walk(start, p, true, &hit);
    if (at != kNone) start = at;
  }
  if (!start_forced && !conflict(start, p, pid)) {
    cav.not_located = true;
    cav.failure = "the point is not in conflict with its own tet";
    return;
  }
  cav.tets.push_back(start);
  m_.tet_flags[start] |= kTetMarked;
  for (TetId t : joined) {
    if (m_.tet_flags[t] & kTetMarked) continue;
    m_.tet_flags[t] |= kTetMarked;
    cav.tets.push_back(t);
  }
  // A tet found not in conflict is flagged (kTetNoConflict) so that it is tested once, not
  // once per cavity face it shares; the flags are cleared when the search ends.
  // Memory latency dominates the search, so loads are started ahead of their use: a tet's
  // adjacency and face markers when it joins the cavity, its neighbours' vertices and flags
  // one tet before it is expanded.
  std::vector<TetId>& outside = scratch_outside_;
  outside.clear();
  auto prefetch_tet = [&](TetId t) {
    __builtin_prefetch(&m_.tet_adjacent[4 * std::size_t(t)]);
    __builtin_prefetch(&r_.face_marker[4 * std::size_t(t)]);
  };
  auto prefetch_neighbours = [&](TetId t) {
    const FaceId* adjs = &m_.tet_adjacent[4 * std::size_t(t)];
    for (int f = 0; f < 4; ++f)
      if (adjs[f] != kNone) {
        __builtin_prefetch(&m_.tet_vertices[4 * std::size_t(adjs[f] >> 2)]);
        __builtin_prefetch(&m_.tet_flags[adjs[f] >> 2]);
      }
  };
  for (std::size_t i = 1; i < cav.tets.size(); ++i) prefetch_tet(cav.tets[i]);
  prefetch_neighbours(cav.tets[0]);
  for (std::size_t i = 0; i < cav.tets.size(); ++i) {
    const TetId t = cav.tets[i];
    const FaceId* adjs = &m_.tet_adjacent[4 * std::size_t(t)];
    if (i + 1 < cav.tets.size()) prefetch_neighbours(cav.tets[i + 1]);
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      const FaceId adj = adjs[f];
      if (adj == kNone) continue;
      const TetId n = adj >> 2;
      if (m_.tet_flags[n] & (kTetMarked | kTetNoConflict)) continue;
      if (!conflict(n, p, pid)) {
        m_.tet_flags[n] |= kTetNoConflict;
        outside.push_back(n);
        continue;
      }
      if (!may_cross && is_surface(fid) && !in_removed(fid)) {
        cav.blocked = fid;  // no need to dig further: the point is not inserted
        break;
      }
      m_.tet_flags[n] |= kTetMarked;
      cav.tets.push_back(n);
      prefetch_tet(n);
    }
    if (cav.blocked != kNone) break;
  }
  for (TetId t : outside) m_.tet_flags[t] &= static_cast<std::uint8_t>(~kTetNoConflict);
  if (cav.blocked != kNone) {
    for (TetId t : cav.tets) m_.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
    cav.failure = "the cavity would cross a surface face";
    return;
  }
  // Classify the faces of the cavity tets: boundary (a new tet on it), open (no neighbour and
  // no new tet: a subfacet being replaced on the outer boundary, or a hull face whose plane
  // holds p), interior (removed; a surface face there is replaced, lost, or blocks).
  for (TetId t : cav.tets) {
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      const FaceId adj = m_.adjacent(t, f);
      const bool surf = is_surface(fid);
      if (adj == kNone) {
        if (surf && in_removed(fid)) {
          cav.open.push_back(fid);
          ++cav.replaced_faces;
        } else if (may_cross) {
          // On the full tetrahedralization a surface point can lie on the hull, or beyond it
          // by rounding: the hull faces whose plane holds it get no tet (a subfacet among them
          // is lost).
          const auto& fv = kFaceVertex[f];
          if (geom::orient3d(pt(m_.vertex(t, fv[0])), pt(m_.vertex(t, fv[1])),
                             pt(m_.vertex(t, fv[2])), p) != Sign::Negative) {
            cav.open.push_back(fid);
            if (surf) cav.lost.push_back(fid);
          } else {
            cav.boundary.push_back(fid);
          }
        } else {
          cav.boundary.push_back(fid);
        }
        continue;
      }
      const TetId n = adj >> 2;
      if (!(m_.tet_flags[n] & kTetMarked)) {
        cav.boundary.push_back(fid);
        continue;
      }
      if (!surf || t > n) continue;
      if (in_removed(fid)) {
        ++cav.replaced_faces;
      } else if (may_cross) {
        cav.lost.push_back(fid);
      } else if (cav.blocked == kNone) {
        cav.blocked = fid;
      }
    }
  }
  for (TetId t : cav.tets) m_.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
  if (cav.blocked != kNone) {
    cav.failure = "the cavity would cross a surface face";
    return;
  }
  {
    std::size_t present = 0;
    for (const Key3& k : removed_keys_) {
      const std::uint32_t* ti = tri_index_.find(k);
      if (ti && !tri_missing_[*ti]) ++present;
    }
    if (cav.replaced_faces != present && !may_cross) {
      cav.failure = "a subfacet being replaced is not inside the cavity";
      return;
    }
  }

  // Vertices on the cavity boundary (stamped), and its edges (a sorted vector, built only
  // when a subsegment is met among the cavity's edges).
  if (vstamp_.size() < m_.num_vertices()) vstamp_.resize(m_.num_vertices(), 0);
  if (++stamp_ == 0) {
    std::fill(vstamp_.begin(), vstamp_.end(), 0);
    stamp_ = 1;
  }
  bool ghost_on_boundary = false;
  for (FaceId b : cav.boundary) {
    const TetId t = b >> 2;
    for (int j : kFaceVertex[b & 3]) {
      const VertexId v = m_.vertex(t, j);
      if (v == kGhost)
        ghost_on_boundary = true;
      else
        vstamp_[v] = stamp_;
    }
  }
  bool have_edges = false;
  double nearest2 = std::numeric_limits<double>::infinity();  // squared (sqrt is monotone)
  for (TetId t : cav.tets) {
    for (int i = 0; i < 4; ++i) {
      const VertexId v = m_.vertex(t, i);
      if (v != kGhost) nearest2 = std::min(nearest2, geom::norm2(geom::sub(pt(v), p)));
      if (v == kGhost ? !ghost_on_boundary : vstamp_[v] != stamp_) {
        // In the crossing mode the cavity is exact, so this is a point on a vertex (e.g. the
        // shared centre of two cocircular subfacets, one already split): try another point.
        cav.not_located = may_cross;
        cav.failure = "the cavity would swallow a vertex";
        return;
      }
    }
    for (const auto& e : geom::kTetEdges) {
      const std::uint64_t k = edge_key(m_.vertex(t, e[0]), m_.vertex(t, e[1]));
      if (k == split_seg || !is_segment(k)) continue;
      if (!have_edges) {
        count_boundary_edges(cav);
        have_edges = true;
      }
      const bool kept = pair_slot(k).count > 0;
      if (kind != Kind::Segment && (!kept || seg_encroached_by(k, p, true))) {
        cav.encroached_segment = k;
        cav.has_encroached_segment = true;
        cav.failure = "the point encroaches a subsegment";
        return;
      }
      if (!kept) {
        if (!may_cross) {
          cav.failure = "the cavity would swallow a subsegment";
          return;
        }
        if (std::find(cav.lost_segments.begin(), cav.lost_segments.end(), k) ==
            cav.lost_segments.end())
          cav.lost_segments.push_back(k);
      }
    }
  }
  cav.nearest = std::sqrt(nearest2);
  if (kind == Kind::Volume) {
    for (FaceId b : cav.boundary) {
      if (!is_surface(b)) continue;
      const std::uint32_t ti = face_triangle(b);
      if (ti != kNone && tri_encroached_by(ti, p)) {
        cav.encroached_face = b;
        cav.failure = "the point encroaches a subfacet";
        return;
      }
    }
  }
  // The star must be Delaunay across its own faces too. That holds by itself where both
  // boundary faces at an edge have a neighbour outside the cavity (not in conflict); at a face
  // with nothing behind it (a non-convex domain without its outside tets) it must be tested:
  // the new tets on two boundary faces that share an edge, apex of one against the sphere of
  // the other (exact, SoS). A failure there means p encroaches that surface face. (On the
  // full tetrahedralization, hull closed by ghosts, the cavity is exactly the conflict region
  // and its star is Delaunay by Bowyer–Watson's lemma: only the manifold test is needed.)
  {
    // Edges where the boundary may be open: the rim of the open faces (the fan of p closes
    // it there).
    std::vector<std::uint64_t>& fan_edges = scratch_fan_edges_;
    fan_edges.clear();
    for (FaceId x : cav.open) {
      const TetId t = x >> 2;
      const auto& fv = kFaceVertex[x & 3];
      const VertexId w[3] = {m_.vertex(t, fv[0]), m_.vertex(t, fv[1]), m_.vertex(t, fv[2])};
      for (int k = 0; k < 3; ++k) fan_edges.push_back(edge_key(w[k], w[(k + 1) % 3]));
    }
    std::sort(fan_edges.begin(), fan_edges.end());
    // On the full tetrahedralization only the manifold test is made: by hashing, and by the
    // sorted scan below (which names the failure) only when the count finds something wrong.
    std::vector<EdgeUse>& uses = scratch_uses_;
    if (!(full_ && star_is_closed_manifold(cav, fan_edges, have_edges))) {
      uses.clear();
      for (FaceId b : cav.boundary) {
        const TetId t = b >> 2;
        const auto& fv = kFaceVertex[b & 3];
        const VertexId w[3] = {m_.vertex(t, fv[0]), m_.vertex(t, fv[1]), m_.vertex(t, fv[2])};
        for (int k = 0; k < 3; ++k)
          uses.push_back({edge_key(w[k], w[(k + 1) % 3]), b, w[(k + 2) % 3]});
      }
      std::sort(uses.begin(), uses.end());
      for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i;
        while (j < uses.size() && uses[j].key == uses[i].key) ++j;
        const std::size_t c = j - i;
        if (c > 2) {
          cav.failure = "the cavity boundary is not a manifold";
          return;
        }
        if (c == 1 && !std::binary_search(fan_edges.begin(), fan_edges.end(), uses[i].key)) {
          cav.failure = "the cavity boundary is not closed";
          return;
        }
        if (c == 2 && !full_) {
          const FaceId b = uses[i].face;
          const VertexId x = uses[i + 1].apex;
          const TetId t = b >> 2;
          const double* q[4];
          std::uint64_t id[4];
          for (int k = 0; k < 4; ++k) {
            const bool is_p = k == int(b & 3);
            q[k] = is_p ? p : pt(m_.vertex(t, k));
            id[k] = is_p ? pid : m_.vertex(t, k);
          }
          if (geom::insphere_sos(q[0], q[1], q[2], q[3], pt(x), id[0], id[1], id[2], id[3], x) ==
              Sign::Positive) {
            const FaceId s0 = uses[i].face, s1 = uses[i + 1].face;
            const FaceId surf = is_surface(s0) ? s0 : is_surface(s1) ? s1 : kNone;
            if (surf != kNone) {
              cav.blocked = surf;
              cav.failure = "the point encroaches a surface face of its cavity";
            } else {
              cav.failure = "the star of the point would not be Delaunay";
            }
            return;
          }
        }
        i = j;
      }
    }
  }
  // Visibility: every new tet (a boundary face with p) positively oriented.
  for (FaceId b : cav.boundary) {
    const TetId t = b >> 2;
    if (m_.is_ghost(t) && (b & 3) != 3) continue;  // a new ghost tet
    const double* q[4];
    for (int i = 0; i < 4; ++i) q[i] = i == int(b & 3) ? p : pt(m_.vertex(t, i));
    if (geom::orient3d(q[0], q[1], q[2], q[3]) != Sign::Positive) {
      if (is_surface(b)) {
        // p lies behind a surface face of a tet it conflicts with (reached around a reflex
        // edge of the domain): that subfacet is not Delaunay with p, i.e. encroached.
        cav.blocked = b;
        cav.failure = "the point lies behind a surface face of its cavity";
      } else {
        cav.failure = "a cavity face is not visible from the point";
      }
      return;
    }
  }
}

void Refiner::count_boundary_edges(const Cavity& cav) {
  pair_reset(3 * cav.boundary.size());
  for (FaceId b : cav.boundary) {
    const TetId t = b >> 2;
    const auto& fv = kFaceVertex[b & 3];
    const VertexId w[3] = {m_.vertex(t, fv[0]), m_.vertex(t, fv[1]), m_.vertex(t, fv[2])};
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t key = edge_key(w[k], w[(k + 1) % 3]);
      PairSlot& sl = pair_slot(key);
      if (sl.count == 0) sl.key = key;
      ++sl.count;
    }
  }
}

bool Refiner::star_is_closed_manifold(const Cavity& cav,
                                      const std::vector<std::uint64_t>& fan_edges, bool counted) {
  if (!counted) count_boundary_edges(cav);
  for (const PairSlot& sl : pair_table_) {
    if (sl.count == 0 || sl.count == 2) continue;
    if (sl.count > 2 || !std::binary_search(fan_edges.begin(), fan_edges.end(), sl.key))
      return false;
  }
  return true;
}

VertexId Refiner::commit(const double* p, Kind kind, const Cavity& cav,
                         const std::vector<std::uint32_t>& removed, std::uint64_t split_seg,
                         double floor_h, std::int32_t apex) {
  const VertexId pid = m_.add_vertex(p);
  h_.push_back(floor_h);
  apex_.push_back(apex);
  size_.push_back(next_size_);
  input_angle_.push_back(180.0);
  seg_ends_.push_back({kNone, kNone});

  // Subfacets lost from the tetrahedralization (faces of other facets inside the cavity).
  std::vector<std::uint32_t>& lost = commit_lost_;
  lost.clear();
  for (FaceId x : cav.lost) {
    const std::uint32_t ti = face_triangle(x);
    if (ti != kNone) lost.push_back(ti);
  }
  // The fans of the replaced subfacets: their boundary edges (directed as in the triangle, so
  // the new triangles keep the facet's orientation and sides), less the split subsegment.
  std::vector<FanEdge>& dedges = commit_fan_;
  dedges.clear();
  for (std::uint32_t ti : removed) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
    for (int k = 0; k < 3; ++k) dedges.push_back({r_.surface_facet[ti], v[k], v[(k + 1) % 3], ti});
  }
  // Replaced subfacets the cavity did not take (crossing mode: a rounded point missed their
  // tets) stay faces of the tetrahedralization but no longer of the surface.
  if (cav.replaced_faces < removed.size()) {
    std::vector<Key3> taken;
    for (FaceId b : cav.open) taken.push_back(face_key(b));
    for (TetId t : cav.tets)
      for (int f = 0; f < 4; ++f) {
        const FaceId fid = 4 * t + static_cast<FaceId>(f);
        if (is_surface(fid)) taken.push_back(face_key(fid));
      }
    std::sort(taken.begin(), taken.end());
    for (std::uint32_t ti : removed) {
      const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
      if (tri_missing_[ti] ||
          std::binary_search(taken.begin(), taken.end(), tri_key(v[0], v[1], v[2])))
        continue;
      for (FaceId side : triangle_faces(ti))
        if (side != kNone) r_.face_marker[side] = kNoFaceMarker;
    }
  }
  for (std::uint32_t ti : removed) kill_triangle(ti);
  std::vector<std::uint32_t>& new_tris = commit_new_tris_;
  new_tris.clear();
  for (const FanEdge& e : dedges) {
    if (edge_key(e.u, e.v) == split_seg) continue;
    bool inner = false;
    for (const FanEdge& o : dedges)
      if (o.facet == e.facet && o.u == e.v && o.v == e.u) inner = true;
    if (inner) continue;
    new_tris.push_back(add_triangle(e.u, e.v, pid, e.facet, tri_side_[e.source]));
  }
  // The new surface triangles by key: the only faces through p that can be surface faces.
  std::vector<std::pair<Key3, std::uint32_t>>& new_keys = commit_new_keys_;
  new_keys.clear();
  for (std::uint32_t ti : new_tris) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
    new_keys.push_back({tri_key(v[0], v[1], v[2]), ti});
  }
  std::sort(new_keys.begin(), new_keys.end());
  std::vector<std::uint8_t>& new_key_found = commit_key_found_;  // a face of a new tet
  new_key_found.assign(new_keys.size(), 0);
  std::uint32_t new_segs[2] = {kNone, kNone};
  if (kind == Kind::Segment) {
    const std::uint32_t old = seg_index_.at(split_seg);
    seg_dead_[old] = 1;
    if (seg_missing_[old]) {
      seg_missing_[old] = 0;
      --pending_missing_;
    }
    seg_index_.erase(split_seg);
    unlink_segment_ends(key_lo(split_seg), key_hi(split_seg));
    int k = 0;
    for (VertexId end : {key_lo(split_seg), key_hi(split_seg)}) {
      const auto si = static_cast<std::uint32_t>(r_.segments.size() / 2);
      r_.segments.push_back(std::min(end, pid));
      r_.segments.push_back(std::max(end, pid));
      seg_dead_.push_back(0);
      seg_missing_.push_back(0);
      seg_facets_.push_back(seg_facets_[old]);
      seg_index_.emplace(edge_key(end, pid), si);
      link_segment_ends(end, pid);
      new_segs[k++] = si;
    }
  }

  // New tets: each boundary face with p in place of the cavity tet's vertex across it.
  std::vector<NewTet>& saved = commit_new_tets_;
  saved.clear();
  bool inherited_dirty = false;
  for (TetId t : cav.tets)
    if (t < tet_bits_.size() && (tet_bits_[t] & kDirty)) inherited_dirty = true;
  std::vector<Key3>& replaced_keys = commit_replaced_;
  replaced_keys.clear();
  for (std::uint32_t ti : removed) {
    const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
    replaced_keys.push_back(tri_key(v[0], v[1], v[2]));
  }
  std::sort(replaced_keys.begin(), replaced_keys.end());
  for (FaceId b : cav.boundary) {
    const TetId t = b >> 2;
    NewTet s;
    for (int i = 0; i < 4; ++i) s.v[i] = m_.vertex(t, i);
    s.f = static_cast<int>(b & 3);
    s.v[s.f] = pid;
    s.outside = m_.adjacent(t, s.f);
    if (s.outside != kNone) {  // written when the new tets are linked to them
      __builtin_prefetch(&m_.tet_adjacent[s.outside], 1);
      __builtin_prefetch(&r_.face_marker[s.outside], 1);
    }
    s.region = m_.tet_region[t];
    s.marked = is_surface(b);
    // On a replaced subfacet that stays a face (the rounded point lies off its plane, on the
    // cavity's side), the new tet lies between that face and the fan of p, i.e. beyond the
    // new surface: it belongs to the region on the far side.
    if (!replaced_keys.empty() &&
        std::binary_search(replaced_keys.begin(), replaced_keys.end(), face_key(b)))
      s.region = s.outside == kNone ? kOutsideRegion : m_.tet_region[s.outside >> 2];
    saved.push_back(s);
  }
  for (TetId t : cav.tets) {
    m_.delete_tet(t);
    if (t < tet_bits_.size()) tet_bits_[t] = 0;
    ++tet_gen_[t];
  }
  for (std::uint32_t ti : lost) mark_missing(ti);
  for (std::uint64_t s : cav.lost_segments) mark_segment_missing(s);

  new_tets_.clear();
  // The faces of the new tets through p, paired by their edge off p in a scratch hash table
  // (each such edge has one or two of them: dig() checked that the boundary is a manifold).
  pair_reset(3 * saved.size());
  bool end_in_star[2] = {false, false};  // the split subsegment's ends are star vertices
  for (const NewTet& s : saved) {
    const TetId nt = m_.new_tet(s.v[0], s.v[1], s.v[2], s.v[3]);
    if (r_.face_marker.size() < 4 * m_.num_tet_slots())
      r_.face_marker.resize(4 * m_.num_tet_slots(), kNoFaceMarker);
    if (tet_bits_.size() < m_.num_tet_slots()) tet_bits_.resize(m_.num_tet_slots(), 0);
    if (tet_gen_.size() < m_.num_tet_slots()) tet_gen_.resize(m_.num_tet_slots(), 0);
    m_.tet_region[nt] = s.region;
    if (s.outside != kNone) m_.link(nt, s.f, s.outside >> 2, static_cast<int>(s.outside & 3));
    for (int g = 0; g < 4; ++g) {
      const FaceId fid = 4 * nt + static_cast<FaceId>(g);
      // Only a boundary face that was a surface face, or a face through p that is one of the
      // new surface triangles, can be a surface triangle.
      std::uint32_t ti = kNone;
      if (g == s.f) {
        if (s.marked) ti = face_triangle(fid);
      } else if (!new_keys.empty()) {
        const Key3 k = face_key(fid);
        const auto it = std::lower_bound(new_keys.begin(), new_keys.end(),
                                         std::make_pair(k, std::uint32_t{0}));
        if (it != new_keys.end() && it->first == k) {
          ti = it->second;
          new_key_found[static_cast<std::size_t>(it - new_keys.begin())] = 1;
        }
      }
      r_.face_marker[fid] = ti == kNone ? kNoFaceMarker : facet_marker_[r_.surface_facet[ti]];
      if (g == s.f) {
        if (s.outside != kNone) r_.face_marker[s.outside] = r_.face_marker[fid];
        continue;
      }
      VertexId uv[2];
      int k = 0;
      for (int j : kFaceVertex[g])
        if (s.v[j] != pid) uv[k++] = s.v[j];
      const std::uint64_t uv_key = edge_key(uv[0], uv[1]);
      PairSlot& sl = pair_slot(uv_key);
      if (sl.count == 0) {
        sl = {uv_key, fid, 1};
      } else if (sl.count == 1) {
        m_.link(sl.face >> 2, static_cast<int>(sl.face & 3), nt, g);
        sl.count = 2;
      }
      if (kind == Kind::Segment)  // only a new subsegment (end, p) is looked for among them
        for (int e = 0; e < 2; ++e)
          end_in_star[e] = end_in_star[e] || uv[0] == (e ? key_hi(split_seg) : key_lo(split_seg)) ||
                           uv[1] == (e ? key_hi(split_seg) : key_lo(split_seg));
    }
    if (s.v[3] != kGhost)
      for (int i = 0; i < 4; ++i) m_.vertex_tet[s.v[i]] = nt;
    new_tets_.push_back(nt);
  }
  // A face through p alone at its edge is a new boundary face (a fan triangle on the outer
  // surface): it has no neighbour.
  // The new subfacets and subsegments must be faces and edges of the star.
  for (std::size_t i = 0; i < new_keys.size(); ++i)
    if (!new_key_found[i]) mark_missing(new_keys[i].second);
  if (kind == Kind::Segment) {
    for (int e = 0; e < 2; ++e) {
      const std::uint32_t si = new_segs[e];
      if (si != kNone && !end_in_star[e])
        mark_segment_missing(edge_key(r_.segments[2 * si], r_.segments[2 * si + 1]));
    }
  }
  if (pending_missing_ > 0 || inherited_dirty) {
    for (TetId t : new_tets_) {
      if (m_.is_ghost(t)) continue;  // always outside
      tet_bits_[t] |= kDirty;
      dirty_list_.push_back(t);
    }
  }
  ++inserted_;
  switch (kind) {
    case Kind::Volume:
      ++st_.volume_points;
      break;
    case Kind::Facet:
      ++st_.facet_points;
      break;
    case Kind::Segment:
      ++st_.segment_points;
      break;
  }
  return pid;
}

void Refiner::push_tet(TetId t) {
  tet_bits_[t] &= static_cast<std::uint8_t>(~kGood);
  if (is_outside(t)) return;
  const double b = badness(t);
  if (b <= 1 && !badness_needs_region_) tet_bits_[t] |= kGood;
  if (b > 1) {
    tets_.push(queue_item(b, t));
  } else if (opt_.sliver_dihedral_degrees > 0) {
    const double angle = min_dihedral_of(t);
    if (angle < opt_.sliver_dihedral_degrees)
      slivers_.push(queue_item(opt_.sliver_dihedral_degrees - angle, t));
  }
}

/// Queue the new tets that are bad (or slivers). Subsegments and subfacets are not split
/// because some vertex lies in their diametral sphere: only a candidate point that would
/// encroach one (or a cavity that lost one) leads to its split, as in TetGen. The surface
/// stays a subset of the tetrahedralization by recovery, not by keeping every subfacet's
/// sphere empty, which on curved surfaces of feature edges multiplies the points many times.
void Refiner::push_new_tets() {
  for (TetId t : new_tets_) push_tet(t);
}

void Refiner::relabel() {
  std::vector<TetId> comp, seeds;
  std::vector<TetId> visited;
  std::map<std::int32_t, std::size_t> votes;
  for (TetId s : dirty_list_) {
    if (s >= m_.num_tet_slots() || m_.is_deleted(s) || !(tet_bits_[s] & kDirty)) continue;
    if (m_.tet_flags[s] & kTetMarked) continue;
    comp.assign(1, s);
    m_.tet_flags[s] |= kTetMarked;
    votes.clear();
    for (std::size_t i = 0; i < comp.size(); ++i) {
      const TetId t = comp[i];
      for (int f = 0; f < 4; ++f) {
        const FaceId fid = 4 * t + static_cast<FaceId>(f);
        const FaceId adj = m_.adjacent(t, f);
        if (is_surface(fid)) {
          const std::uint32_t ti = face_triangle(fid);
          if (ti != kNone) ++votes[tri_side_[ti][face_side(fid, ti)]];
          continue;
        }
        if (adj == kNone) {
          ++votes[kOutsideRegion];
          continue;
        }
        const TetId n = adj >> 2;
        if (!(tet_bits_[n] & kDirty)) {
          ++votes[m_.tet_region[n]];
          continue;
        }
        if (m_.tet_flags[n] & kTetMarked) continue;
        m_.tet_flags[n] |= kTetMarked;
        comp.push_back(n);
      }
    }
    if (votes.size() > 1) ++st_.label_conflicts;
    if (!votes.empty()) {
      std::int32_t best = votes.begin()->first;
      std::size_t most = 0;
      for (const auto& [region, count] : votes)
        if (count > most) {
          most = count;
          best = region;
        }
      for (TetId t : comp) m_.tet_region[t] = best;
    }
    visited.insert(visited.end(), comp.begin(), comp.end());
  }
  for (TetId t : visited) {
    m_.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
    tet_bits_[t] &= static_cast<std::uint8_t>(~kDirty);
    push_tet(t);
  }
  dirty_list_.clear();
}

// --- splits ------------------------------------------------------------------------------------

bool Refiner::split_segment(std::uint64_t s, double floor, int depth, std::string* why) {
  const std::uint32_t* sit = seg_index_.find(s);
  if (!sit) return false;
  const std::uint32_t si = *sit;
  const bool lost = seg_missing_[si] != 0;
  const VertexId a = key_lo(s), b = key_hi(s);
  const double len = geom::distance(pt(a), pt(b));
  // The floor of the subsegment's own ends: a split asked for by a tet (whose vertices may have
  // a much larger spacing, e.g. across a thin layer) is held to the local scale.
  floor = std::min(floor, point_floor({a, b}, 0));
  // Concentric shells (Ruppert 1995, Shewchuk 1998): next to an input vertex where features
  // meet at a small angle, split at a power of two from it, so that splits on the segments
  // around it meet at the same radii instead of cascading.
  Vec3 m = geom::midpoint(pt(a), pt(b));
  const bool acute_a = a < initial_vertices_ && input_angle_[a] < 80.0;
  const bool acute_b = b < initial_vertices_ && input_angle_[b] < 80.0;
  if (acute_a != acute_b) {
    const VertexId apex = acute_a ? a : b, other = acute_a ? b : a;
    const double d = std::exp2(std::round(std::log2(0.5 * len)));
    const double t = d / len;
    if (t > 0.25 && t < 0.75) {
      const Vec3 dir = geom::sub(pt(other), pt(apex));
      m = geom::add(Vec3{pt(apex)[0], pt(apex)[1], pt(apex)[2]}, geom::scale(dir, t));
    }
  }
  if (lost) floor *= kRecoveryFloorFactor;
  auto give_up = [&](const std::string& reason) {
    if (lost) fail(reason);
    if (why && why->empty()) *why = reason;
    return false;
  };
  const double r_new = std::min(geom::distance(m.data(), pt(a)), geom::distance(m.data(), pt(b)));
  if (r_new < floor) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "subsegment (%u,%u) of length %.3g is at the size floor %.3g",
                  a, b, len, floor);
    return give_up(buf);
  }
  TetId start = lost ? kNone : find_edge_tet(a, b);
  const ScratchLease lease(*this);
  // The tets around the subsegment, then those of its subfacets.
  std::vector<TetId>& forced = lease.s.forced;
  if (start != kNone && !crossing_) {  // dig() takes no forced tets in the crossing mode
    search(
        start, [](TetId) { return false; },
        [&](TetId t, int f) {
          // face f contains the edge only if the opposite vertex is neither end
          const VertexId opp = m_.vertex(t, f);
          return opp == a || opp == b ? Step::Skip : Step::Cross;
        },
        &forced);
  } else if (start == kNone) {
    const TetId near = m_.vertex_tet[a];
    FaceId hit = kNone;
    if (near != kNone && !m_.is_deleted(near)) start = walk(near, m.data(), true, &hit);
    if (start == kNone) return give_up("subsegment split point not located");
  }
  // The subfacets replaced: on every facet around the subsegment, the triangles at it and
  // those whose circumcircle holds the split point.
  std::vector<std::uint32_t>& removed = lease.s.removed;
  std::vector<std::uint32_t>& seeds = lease.s.seeds;
  const VertexId pid = static_cast<VertexId>(m_.num_vertices());
  Cavity& cav = lease.s.cav;
  const double t0 = geom::distance(m.data(), pt(a)) / len;
  for (int attempt = 0;; ++attempt) {
    removed.clear();
    for (std::uint32_t facet : seg_facets_[si]) {
      seeds.clear();
      const std::array<std::uint32_t, 2>* at = edge_tris_.find(EdgeFacetKey{s, facet});
      if (!at) continue;
      for (std::uint32_t ti : *at)
        if (ti != kNone) seeds.push_back(ti);
      facet_cavity(m.data(), seeds, removed);
    }
    set_removed_keys(removed);
    force_replaced(removed, forced);
    dig(m.data(), pid, start, Kind::Segment, s, cav, forced);
    removed_keys_.clear();
    if (!cav.not_located || !crossing_ || attempt >= 6) break;
    // The rounded point lies beyond the hull, in no circumsphere: try nearby points of the
    // subsegment (each rounds differently).
    const double t = t0 + (attempt % 2 ? -1.0 : 1.0) * std::ldexp(1.0, -7 + attempt / 2);
    m = geom::add(Vec3{pt(a)[0], pt(a)[1], pt(a)[2]}, geom::scale(geom::sub(pt(b), pt(a)), t));
  }
  if (cav.failure) {
    if (cav.blocked != kNone && !lost) {
      const std::uint32_t ti = face_triangle(cav.blocked);
      if (depth < 2 && ti != kNone && split_facet(ti, floor, depth + 1, why)) return true;
      if (level_ < kMaxDeferrals) seg_queue_.push_back({s, a, level_ + 1});
      defer_facet(ti);
    }
    return give_up(std::string("subsegment split rejected: ") + cav.failure);
  }
  if (cav.nearest < std::max(floor, kTooClose * r_new)) {
    ++st_.rejected;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "subsegment (%u,%u) split point within %.3g of a vertex (size floor %.3g)", a, b,
                  cav.nearest, floor);
    return give_up(buf);
  }
  const std::int32_t region = m_.tet_region[start] == kOutsideRegion ? 0 : m_.tet_region[start];
  next_size_ = size_at(m.data(), {a, b});
  commit(m.data(), Kind::Segment, cav, removed, s, point_spacing({a, b}, region),
         apex_near(m.data(), {a, b}));
  push_new_tets();
  return true;
}

bool Refiner::split_facet(std::uint32_t ti, double floor, int depth, std::string* why) {
  if (tri_dead_[ti]) return false;
  const bool lost = tri_missing_[ti] != 0;
  const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
  const VertexId a = v[0], b = v[1], c = v[2];
  floor = std::min(floor, point_floor({a, b, c}, 0));  // as for subsegments
  Vec3 cc = geom::triangle_circumcenter(pt(a), pt(b), pt(c));
  const double rad = geom::triangle_circumradius(pt(a), pt(b), pt(c));
  auto give_up = [&](const std::string& reason) {
    if (lost) fail(reason);
    if (why && why->empty()) *why = reason;
    return false;
  };
  if (!std::isfinite(rad)) return give_up("degenerate subfacet");
  // Recovering a lost subfacet may go below the usual floor (and so may the subsegment split
  // it leads to).
  if (lost) floor *= kRecoveryFloorFactor;
  // A subsegment of the triangle that the centre encroaches is split instead.
  for (int k = 0; k < 3; ++k) {
    const std::uint64_t e = edge_key(v[k], v[(k + 1) % 3]);
    if (is_segment(e) && seg_encroached_by(e, cc.data(), true))
      return depth < 3 && split_segment(e, floor, depth + 1, why);
  }
  if (rad < floor) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "subfacet (%u,%u,%u) of circumradius %.3g is at the size floor %.3g", a, b, c,
                  rad, floor);
    return give_up(buf);
  }
  // Walk in the facet to the triangle that holds the centre; a subsegment on the way is
  // encroached (the centre lies beyond it) and is split instead (Shewchuk 1998).
  const VertexId pid = static_cast<VertexId>(m_.num_vertices());
  const ScratchLease lease(*this);
  Cavity& cav = lease.s.cav;
  std::vector<std::uint32_t>& removed = lease.s.removed;
  std::vector<TetId>& forced = lease.s.forced;
  std::vector<std::uint32_t>& seeds = lease.s.seeds;
  TetId start = kNone;
  const Vec3 centroid = geom::scale(geom::add(geom::add(Vec3{pt(a)[0], pt(a)[1], pt(a)[2]},
                                                        Vec3{pt(b)[0], pt(b)[1], pt(b)[2]}),
                                              Vec3{pt(c)[0], pt(c)[1], pt(c)[2]}),
                                    1.0 / 3);
  const Vec3 centre = cc;
  for (int attempt = 0;; ++attempt) {
    std::uint64_t crossed = 0;
    const std::uint32_t home = facet_walk(ti, cc.data(), &crossed);
    if (home == kNone) {
      if (crossed != 0) return depth < 3 && split_segment(crossed, floor, depth + 1, why);
      return give_up("subfacet circumcentre lies outside its facet");
    }
    start = tri_missing_[home] ? kNone : find_triangle_tet(home);
    if (start == kNone) {
      const TetId near = tet_near(home);
      FaceId hit = kNone;
      if (near != kNone) start = walk(near, cc.data(), true, &hit);
      if (start == kNone) return give_up("subfacet circumcentre not located");
    }
    removed.clear();
    forced.clear();
    seeds.assign(1, home);
    facet_cavity(cc.data(), seeds, removed);
    set_removed_keys(removed);
    force_replaced(removed, forced);
    dig(cc.data(), pid, start, Kind::Facet, ~std::uint64_t{0}, cav, forced);
    removed_keys_.clear();
    if (!cav.not_located || !crossing_ || attempt >= 4) break;
    // The rounded centre lies beyond the hull, in no circumsphere: try points a little
    // towards the centroid (still in the facet, still well inside the circumcircle).
    cc = geom::add(centre, geom::scale(geom::sub(centroid, centre), std::ldexp(1.0, attempt - 7)));
  }
  if (cav.has_encroached_segment)
    return depth < 3 && split_segment(cav.encroached_segment, floor, depth + 1, why);
  if (cav.failure) {
    if (cav.blocked != kNone && !lost) {
      const std::uint32_t tj = face_triangle(cav.blocked);
      if (depth < 2 && tj != kNone && tj != ti && split_facet(tj, floor, depth + 1, why))
        return true;
      if (tj != ti) {
        defer_facet(ti);
        defer_facet(tj);
      }
    }
    return give_up(std::string("subfacet split rejected: ") + cav.failure);
  }
  if (cav.nearest < std::max(floor, kTooClose * rad)) {
    ++st_.rejected;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "subfacet (%u,%u,%u) split point within %.3g of a vertex (size floor %.3g)", a,
                  b, c, cav.nearest, floor);
    return give_up(buf);
  }
  const std::int32_t region = m_.tet_region[start] == kOutsideRegion ? 0 : m_.tet_region[start];
  next_size_ = size_at(cc.data(), {a, b, c});
  commit(cc.data(), Kind::Facet, cav, removed, ~std::uint64_t{0},
         point_spacing({a, b, c}, region), apex_near(cc.data(), {a, b, c}));
  push_new_tets();
  return true;
}

bool Refiner::split_tet(TetId t, std::string* why, bool sliver) {
  const VertexId a = m_.vertex(t, 0), b = m_.vertex(t, 1), c = m_.vertex(t, 2), d = m_.vertex(t, 3);
  const geom::Sphere s = geom::tet_circumsphere(pt(a), pt(b), pt(c), pt(d));
  const double floor = tet_floor(t);
  if (!std::isfinite(s.radius)) {
    *why = "flat tet";
    return false;
  }
  auto too_close = [&](double nearest) {
    ++st_.rejected;
    char buf[160];
    std::snprintf(buf, sizeof buf, "circumcentre within %.3g of a vertex (size floor %.3g)",
                  nearest, floor);
    *why = buf;
    return false;
  };
  // No vertex is nearer the centre than the tet's own (empty sphere), so a centre at the
  // tet's vertices closer than the floor is refused before any search, and nothing (an
  // encroached subsegment or subfacet) is split on behalf of a tet that small.
  if (s.radius < floor) return sliver ? false : too_close(s.radius);
  FaceId hit = kNone;
  const TetId loc = walk(t, s.center.data(), false, &hit);
  if (sliver) {
    // Only an insertion that needs nothing else: no encroachment, no crossing, the floor.
    if (loc == kNone) return false;
    const ScratchLease lease(*this);
    Cavity& cav = lease.s.cav;
    removed_keys_.clear();
    const VertexId pid = static_cast<VertexId>(m_.num_vertices());
    dig(s.center.data(), pid, loc, Kind::Volume, ~std::uint64_t{0}, cav, {});
    if (cav.failure || cav.nearest < std::max(floor, kTooClose * s.radius)) return false;
    next_size_ = size_at(s.center.data(), {a, b, c, d});
    commit(s.center.data(), Kind::Volume, cav, {}, ~std::uint64_t{0},
           point_spacing({a, b, c, d}, m_.tet_region[t]), apex_near(s.center.data(), {a, b, c, d}));
    ++st_.sliver_points;
    push_new_tets();
    return true;
  }
  if (loc == kNone) {
    ++st_.rejected;
    const std::uint32_t ti = hit == kNone ? kNone : face_triangle(hit);
    if (ti == kNone) {
      *why = "circumcentre walk failed";
      return false;
    }
    return split_facet(ti, floor, 0, why);
  }
  const VertexId pid = static_cast<VertexId>(m_.num_vertices());
  const ScratchLease lease(*this);
  Cavity& cav = lease.s.cav;
  removed_keys_.clear();
  dig(s.center.data(), pid, loc, Kind::Volume, ~std::uint64_t{0}, cav, {});
  if (cav.has_encroached_segment) {
    ++st_.rejected;
    return split_segment(cav.encroached_segment, floor, 0, why);
  }
  if (cav.encroached_face != kNone) {
    ++st_.rejected;
    return split_facet(face_triangle(cav.encroached_face), floor, 0, why);
  }
  if (cav.blocked != kNone) {
    ++st_.rejected;
    const std::uint32_t ti = face_triangle(cav.blocked);
    if (ti != kNone) return split_facet(ti, floor, 0, why);
  }
  if (cav.failure) {
    *why = std::string("circumcentre rejected: ") + cav.failure;
    return false;
  }
  if (cav.nearest < std::max(floor, kTooClose * s.radius)) return too_close(cav.nearest);
  const std::int32_t region = m_.tet_region[t];
  next_size_ = size_at(s.center.data(), {a, b, c, d});
  commit(s.center.data(), Kind::Volume, cav, {}, ~std::uint64_t{0},
         point_spacing({a, b, c, d}, region), apex_near(s.center.data(), {a, b, c, d}));
  push_new_tets();
  return true;
}

// --- driver ------------------------------------------------------------------------------------

std::string Refiner::angle_note(const double* p) const {
  const SmallAngle* best = nullptr;
  double bd = std::numeric_limits<double>::infinity();
  for (const SmallAngle& sa : small_angles_) {
    const double d = apex_distance(sa, p);
    if (d < bd) {
      bd = d;
      best = &sa;
    }
  }
  if (!best) return " (no small input angle)";
  char buf[200];
  if (best->a == best->b)
    std::snprintf(buf, sizeof buf,
                  " (small input angle at vertex %u: %.1f degrees between subsegments; "
                  "distance %.3g)",
                  best->a, best->degrees, bd);
  else
    std::snprintf(buf, sizeof buf,
                  " (small input angle at vertex %u: %.1f degrees between facets along edge "
                  "(%u,%u); distance %.3g)",
                  best->a, best->degrees, best->a, best->b, bd);
  return buf;
}

bool Refiner::run() {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt_.radius_edge_bound != 0 && !(opt_.radius_edge_bound >= 1.1))
    throw std::invalid_argument("refine: radius_edge_bound must be 0 or at least 1.1 (got " +
                                std::to_string(opt_.radius_edge_bound) + ")");
  if (r_.face_marker.size() != 4 * m_.num_tet_slots())
    throw std::invalid_argument("refine: face_marker must have 4 entries per tet slot");
  if (m_.tet_region.empty()) m_.tet_region.assign(m_.num_tet_slots(), 0);
  st_.tets_before = m_.num_live_tets();
  initial_vertices_ = m_.num_vertices();
  size_.assign(m_.num_vertices(), std::numeric_limits<double>::infinity());
  if (!opt_.vertex_size.empty()) {
    if (opt_.vertex_size.size() != m_.num_vertices())
      throw std::invalid_argument("refine: vertex_size has " +
                                  std::to_string(opt_.vertex_size.size()) +
                                  " entries for a mesh of " + std::to_string(m_.num_vertices()) +
                                  " vertices");
    for (std::size_t v = 0; v < size_.size(); ++v) {
      const double sz = opt_.vertex_size[v];
      if (sz > 0 && std::isfinite(sz)) {
        size_[v] = sz;
        sized_ = true;
      }
    }
  }
  build_maps();
  badness_needs_region_ = opt_.max_volume > 0 || !region_max_volume_.empty() || sized_;
  compute_floors();
  compute_input_angles();
  full_ = crossing_ && build_full_triangulation();
  if (!full_) crossing_ = false;  // lost faces are recovered only with the outside present
  st_.crossing = crossing_;
  build_surface();
  m_.vertex_tet.assign(m_.num_vertices(), kNone);
  for (TetId t = 0; t < m_.num_tet_slots(); ++t)
    if (!m_.is_deleted(t) && !m_.is_ghost(t))
      for (int i = 0; i < 4; ++i) m_.vertex_tet[m_.vertex(t, i)] = t;
  tet_bits_.assign(m_.num_tet_slots(), 0);
  tet_gen_.assign(m_.num_tet_slots(), 0);
  reserve_growth();

  // Initial queues: encroached subsegments and subfacets, then bad tets.
  new_tets_.clear();
  for (TetId t = 0; t < m_.num_tet_slots(); ++t)
    if (!m_.is_deleted(t)) new_tets_.push_back(t);
  push_new_tets();
  new_tets_.clear();

  std::unordered_map<std::uint32_t, int> attempts;  // splits tried per lost subfacet
  std::size_t last_report = 0;
  while (!failed_) {
    const bool limit = inserted_ >= opt_.max_steiner_points;
    if (limit && pending_missing_ == 0) {
      if (!dirty_list_.empty()) relabel();
      st_.steiner_limit_reached = true;
      break;
    }
    if (opt_.progress && inserted_ >= last_report + 1000) {
      last_report = inserted_;
      opt_.progress(inserted_, tets_.size());
    }
    if (!seg_queue_.empty()) {
      const SegItem it = seg_queue_.back();
      seg_queue_.pop_back();
      const std::uint32_t* si = seg_index_.find(it.key);
      if (!si) continue;
      if (limit && !seg_missing_[*si]) continue;
      level_ = it.level;
      split_segment(it.key, point_floor({key_lo(it.key), key_hi(it.key), it.v}, 0), 0, nullptr);
      level_ = 0;
      continue;
    }
    if (!miss_queue_.empty()) {
      const std::uint32_t ti = miss_queue_.back();
      miss_queue_.pop_back();
      if (tri_dead_[ti] || !tri_missing_[ti]) continue;
      const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(ti)];
      std::string why_lost;
      split_facet(ti, point_floor({v[0], v[1], v[2]}, 0), 0, &why_lost);
      if (!failed_ && !tri_dead_[ti] && tri_missing_[ti]) {
        if (++attempts[ti] > 8)
          fail("lost subfacet " + std::to_string(ti) + " still lost after 8 attempts: " +
               why_lost);
        else
          miss_queue_.insert(miss_queue_.begin(), ti);  // after the splits it queued
      }
      continue;
    }
    if (pending_missing_ > 0) {
      fail("a lost subfacet is queued nowhere");  // cannot happen, but never go on unsure
      break;
    }
    if (!dirty_list_.empty()) {
      relabel();
      continue;
    }
    if (limit) continue;
    if (!tri_queue_.empty()) {
      const TriItem it = tri_queue_.back();
      tri_queue_.pop_back();
      if (tri_dead_[it.ti]) continue;
      const std::uint32_t* v = &r_.surface_triangles[3 * std::size_t(it.ti)];
      level_ = it.level;
      split_facet(it.ti, point_floor({v[0], v[1], v[2]}, 0), 0, nullptr);
      level_ = 0;
      continue;
    }
    if (tets_.empty()) {
      // Sliver-aware: good tets below the sliver angle, when their circumcentre can go in as
      // it is, at most as many points as the mesh had when this phase began.
      if (slivers_.empty()) break;
      if (sliver_budget_ == kNoBudget) sliver_budget_ = m_.num_vertices();
      if (st_.sliver_points >= sliver_budget_) break;
      const QueueItem item = slivers_.top();
      slivers_.pop();
      const TetId t = item.tet;
      if (!still_queued_tet(item)) continue;
      std::string why;
      split_tet(t, &why, /*sliver=*/true);
      continue;
    }
    const QueueItem item = tets_.top();
    tets_.pop();
    const TetId t = item.tet;
    // The badness of an unchanged tet changes only with its region's volume bound (relabel()
    // may move it); without volume bounds or sizes it is the priority it was queued with.
    if (!still_queued_tet(item) || (badness_needs_region_ && badness(t) <= 1)) continue;
    std::string why;
    const std::size_t queued = seg_queue_.size() + tri_queue_.size() + miss_queue_.size();
    if (split_tet(t, &why)) {
      if (!m_.is_deleted(t)) {
        if ((tet_gen_[t] & kGenMask) == item.gen) push_tet(t);
      }
    } else if (seg_queue_.size() + tri_queue_.size() + miss_queue_.size() > queued &&
               item.retries < kMaxDeferrals) {
      QueueItem again = item;  // its split waits for the subfacets queued in front of it
      ++again.retries;
      tets_.push(again);
    } else {
      // The split failed, so nothing was inserted: t is still the queued tet.
      std::array<VertexId, 4> q{m_.vertex(t, 0), m_.vertex(t, 1), m_.vertex(t, 2), m_.vertex(t, 3)};
      std::sort(q.begin(), q.end());
      const auto [at, added] =
          reasons_.try_emplace(q, static_cast<std::uint32_t>(reason_texts_.size()));
      if (added)
        reason_texts_.push_back(std::move(why));
      else
        reason_texts_[*at] = std::move(why);
    }
  }
  if (failed_) return false;
  if (crossing_ && !regions_bounded_by_surface()) return false;
  if (opt_.progress) opt_.progress(inserted_, tets_.size());
  finish();
  st_.seconds = seconds_since(t0);
  return true;
}

bool Refiner::regions_bounded_by_surface() {
  if (pending_missing_ != 0) {
    fail("a subfacet is still lost at the end");
    return false;
  }
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t) || is_outside(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId fid = 4 * t + static_cast<FaceId>(f);
      const FaceId adj = m_.adjacent(t, f);
      const std::int32_t other = adj == kNone ? kOutsideRegion : m_.tet_region[adj >> 2];
      if (other != m_.tet_region[t] && !is_surface(fid)) {
        const Key3 k = face_key(fid);
        fail("regions " + std::to_string(m_.tet_region[t]) + " and " + std::to_string(other) +
             " meet across face (" + std::to_string(k[0]) + "," + std::to_string(k[1]) + "," +
             std::to_string(k[2]) + "), which is no surface triangle");
        return false;
      }
    }
  }
  return true;
}

void Refiner::finish() {
  // Remaining bad tets, with reasons.
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t) || is_outside(t) || (tet_bits_[t] & kGood)) continue;
    double ratio = 0;
    if (badness(t, &ratio) <= 1) continue;
    ++st_.remaining_bad;
    if (st_.remaining.size() >= kMaxListed) continue;
    RemainingBadTet rb;
    for (int i = 0; i < 4; ++i) rb.vertices[i] = m_.vertex(t, i);
    rb.radius_edge = ratio;
    std::array<VertexId, 4> q = rb.vertices;
    std::sort(q.begin(), q.end());
    const std::uint32_t* it = reasons_.find(q);
    std::string why = it != nullptr               ? reason_texts_[*it]
                      : st_.steiner_limit_reached ? std::string("Steiner point limit reached")
                                                  : std::string("left after its split");
    const Vec3 cen = geom::scale(geom::add(geom::add(Vec3{pt(q[0])[0], pt(q[0])[1], pt(q[0])[2]},
                                                     Vec3{pt(q[1])[0], pt(q[1])[1], pt(q[1])[2]}),
                                           geom::add(Vec3{pt(q[2])[0], pt(q[2])[1], pt(q[2])[2]},
                                                     Vec3{pt(q[3])[0], pt(q[3])[1], pt(q[3])[2]})),
                                 0.25);
    rb.reason = why + angle_note(cen.data());
    st_.remaining.push_back(std::move(rb));
  }

  // The outside tets go; their domain neighbours see kNone.
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    if (m_.is_deleted(t) || !is_outside(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId adj = m_.adjacent(t, f);
      if (adj != kNone && !is_outside(adj >> 2)) m_.tet_adjacent[adj] = kNone;
    }
    m_.delete_tet(t);
  }
  // Compact: tets (face markers follow), surface triangles, subsegments.
  {
    std::vector<int> fm;
    fm.reserve(4 * m_.num_live_tets());
    for (TetId t = 0; t < m_.num_tet_slots(); ++t)
      if (!m_.is_deleted(t))
        for (int f = 0; f < 4; ++f) fm.push_back(r_.face_marker[4 * std::size_t(t) + f]);
    m_.compact();
    r_.face_marker.swap(fm);
  }
  for (VertexId v = 0; v < m_.num_vertices(); ++v)
    if (m_.vertex_tet[v] != kNone && m_.vertex_tet[v] >= m_.num_tet_slots())
      m_.vertex_tet[v] = kNone;
  {
    // Only the surface triangles that bound a region stay (those between two outside tets, in
    // a volume hole or outside the domain, are dropped as mesh() drops them).
    std::vector<std::uint8_t> bounds(r_.surface_facet.size(), 0);
    for (TetId t = 0; t < m_.num_tet_slots(); ++t)
      for (int f = 0; f < 4; ++f) {
        const FaceId fid = 4 * t + static_cast<FaceId>(f);
        if (!is_surface(fid)) continue;
        const std::uint32_t ti = face_triangle(fid);
        if (ti != kNone) bounds[ti] = 1;
      }
    std::vector<std::uint32_t> tris, facets;
    for (std::size_t i = 0; i < r_.surface_facet.size(); ++i) {
      if (tri_dead_[i] || !bounds[i]) continue;
      tris.insert(tris.end(), r_.surface_triangles.begin() + 3 * i,
                  r_.surface_triangles.begin() + 3 * i + 3);
      facets.push_back(r_.surface_facet[i]);
    }
    r_.surface_triangles.swap(tris);
    r_.surface_facet.swap(facets);
  }
  {
    std::vector<std::uint32_t> segs;
    for (std::size_t i = 0; i < seg_dead_.size(); ++i)
      if (!seg_dead_[i]) segs.insert(segs.end(), {r_.segments[2 * i], r_.segments[2 * i + 1]});
    r_.segments.swap(segs);
  }
  // Regions' counts and volumes; the result's stats.
  for (RegionSummary& g : r_.regions) {
    g.tets = 0;
    g.volume = 0;
  }
  for (TetId t = 0; t < m_.num_tet_slots(); ++t) {
    const auto it =
        std::lower_bound(r_.regions.begin(), r_.regions.end(), m_.tet_region[t],
                         [](const RegionSummary& g, std::int32_t id) { return g.id < id; });
    if (it == r_.regions.end() || it->id != m_.tet_region[t]) continue;
    ++it->tets;
    it->volume += geom::tet_signed_volume(pt(m_.vertex(t, 0)), pt(m_.vertex(t, 1)),
                                          pt(m_.vertex(t, 2)), pt(m_.vertex(t, 3)));
  }
  st_.tets_after = m_.num_live_tets();
  r_.stats.vertices = m_.num_vertices();
  r_.stats.tets = m_.num_live_tets();
  r_.stats.surface_triangles = r_.surface_facet.size();
}

}  // namespace

RefineStats refine(MeshResult& result, const RefineOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  // The full tetrahedralization from mesh(), out of the copy kept for a restart (the
  // conservative mode does without it).
  TetMesh handed = std::move(result.full_triangulation);
  result.full_triangulation = TetMesh{};
  const MeshResult original = result;
  RefineStats stats;
  {
    Refiner refiner(result, options, stats, /*crossing=*/true, &handed);
    if (refiner.run()) return stats;
  }
  // A lost subfacet could not be recovered: start over, no cavity crossing another facet.
  const std::size_t lost = stats.lost_subfacets + stats.lost_subsegments;
  const std::string reason = stats.restart_reason;
  result = original;
  stats = RefineStats{};
  stats.restart_reason = reason;
  Refiner conservative(result, options, stats, /*crossing=*/false);
  if (!conservative.run()) {
    // Not even so (a numerical accident kept a subfacet out of the mesh): leave the mesh as
    // it was, every bad tet reported.
    result = original;
    RefineStats none;
    none.remaining_bad = 0;
    RefineOptions count_only = options;
    count_only.max_steiner_points = 0;
    count_only.progress = nullptr;
    Refiner report(result, count_only, none, false);
    report.run();
    none.restarted = true;
    none.restart_reason = reason;
    none.seconds = seconds_since(t0);
    return none;
  }
  stats.restarted = true;
  stats.lost_before_restart = lost;
  stats.seconds = seconds_since(t0);
  return stats;
}

}  // namespace delmesh
