#pragma once
/// \file
/// The refiner's class, shared by the files of the refine layer (one file per job: setup.cpp,
/// sizing.cpp, subfacets.cpp, locate.cpp, cavity.cpp, insertion.cpp, split_segment.cpp,
/// split_facet.cpp, split_volume.cpp, driver.cpp; docs/refine.md, "Source layout"). Not
/// installed.
///
/// Delaunay refinement of a boundary-conforming mesh (refine.hpp, DESIGN.md §9, docs/refine.md).
///
/// Shewchuk 1998 ("Tetrahedral mesh generation by Delaunay refinement"), Si 2015 (TetGen):
/// queues of encroached subsegments, lost subfacets, encroached subfacets and bad tets, served in
/// that order. Refinement works on the Delaunay tetrahedralization of all vertices (the domain's
/// tets and the tets outside it, up to the convex hull), so every insertion is a plain
/// Bowyer–Watson cavity dug with the exact SoS insphere (vertex ids as indices, like the kernel
/// and the checker) and the mesh stays Delaunay. The surface is kept apart from the tets: every
/// facet is its own two-dimensional Delaunay triangulation (constrained by its subsegments),
/// updated by two-dimensional Bowyer–Watson when a point is inserted on it. A tet circumcentre is
/// never inserted if its cavity would cross a surface face (that subfacet is split instead); a
/// point on a facet or subsegment may remove faces of other facets from the tetrahedralization —
/// those subfacets are *lost* and are split in turn until every one is a face again (Shewchuk's
/// recovery of missing subfacets), before any tet is split. Regions are read again, by flood fill
/// bounded by the surface, over the tets made while a subfacet was lost. If a lost subfacet
/// cannot be split (size floor), the run starts over in the conservative mode, where no cavity
/// crosses a surface face of another facet and the mesh conforms after every insertion.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/measures.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/traversal.hpp"
#include "delmesh/refine/refine.hpp"
#include "mesh/keys.hpp"
#include "refine/edge_index.hpp"
#include "refine/subfacets.hpp"
#include "refine/subsegments.hpp"

namespace delmesh::refine_detail {

using geom::Vec3;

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
      : r_(r), m_(r.mesh), opt_(opt), st_(st), crossing_(crossing), handed_(handed), sf_(r) {}

  /// False when a lost subfacet or subsegment could not be recovered (the result is then
  /// unusable and refinement must start over in the conservative mode).
  bool run();

 private:
  // --- setup (setup.cpp) ---------------------------------------------------------------------
  /// Checks the options and the input, then builds the indexes, the floors, the full
  /// tetrahedralization and the surface record, in that order (the floors read the domain
  /// mesh before the full tetrahedralization replaces it).
  void set_up();
  /// The subfacet and subsegment indexes (feature edges the surface implies added), the
  /// facets' markers, the regions' volume bounds.
  void build_maps();
  /// Replace the domain mesh by the Delaunay tetrahedralization of its vertices, outside tets
  /// tagged kOutsideRegion. False (mesh untouched) when the domain's tets are not all in it.
  bool build_full_triangulation();
  /// Take `f` (MeshResult::full_triangulation) as the full tetrahedralization: true (and `f`
  /// moved into the mesh) when it has the domain mesh's coordinates, no free slot, ghosts and
  /// outside tets tagged kOutsideRegion, and its other tets are the domain tets in slot order
  /// (same vertices in the same order, same regions). False: nothing changed.
  bool take_full_triangulation(TetMesh& f);
  /// The facets' edge records, face markers of the mesh, the regions on the sides of each
  /// subfacet, the subfacets that are no face (lost), the facets around each subsegment.
  void build_surface();
  /// Capacity for the arrays that grow with every insertion, several times their initial
  /// size, so they are not copied (and their new memory touched) at every doubling.
  void reserve_growth();

  // --- sizing (sizing.cpp) -------------------------------------------------------------------
  /// size_ from RefineOptions::vertex_size (checked against the vertex count).
  void init_sizes();
  /// h_: per vertex, its shortest incident edge in the initial mesh.
  void compute_floors();
  void compute_input_angles();
  double max_volume_of(TetId t) const;
  /// Badness of live tet t: > 1 means bad.
  double badness(TetId t, double* ratio_out = nullptr) const;
  double tet_floor(TetId t) const;
  /// The spacing a point splitting the element with vertices vs inherits.
  double point_spacing(std::initializer_list<VertexId> vs, std::int32_t region) const;
  double point_floor(std::initializer_list<VertexId> vs, std::int32_t region) const;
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
  /// The small input angle nearest p, for the report of a tet left bad there.
  std::string angle_note(const double* p) const;

  // --- geometry and lookups ------------------------------------------------------------------
  const double* pt(VertexId v) const { return m_.point(v); }
  bool is_surface(FaceId f) const { return r_.face_marker[f] != kNoFaceMarker; }
  bool is_outside(TetId t) const { return m_.tet_region[t] == kOutsideRegion; }
  TriKey face_key(FaceId f) const {
    const TetId t = f >> 2;
    const auto& fv = kFaceVertex[f & 3];
    return sorted_triple(m_.vertex(t, fv[0]), m_.vertex(t, fv[1]), m_.vertex(t, fv[2]));
  }
  std::uint32_t face_triangle(FaceId f) const { return sf_.find(face_key(f)); }
  std::uint32_t face_facet(FaceId f) const {
    const std::uint32_t ti = face_triangle(f);
    return ti == kNone ? kNone : sf_.facet(ti);
  }
  /// 0 when face f lists the vertices of surface triangle ti in the same cyclic order, else 1.
  int face_side(FaceId f, std::uint32_t ti) const {
    const TetId t = f >> 2;
    const auto& fv = kFaceVertex[f & 3];
    const std::uint32_t* v = sf_.vertices(ti);
    const VertexId x = m_.vertex(t, fv[0]), y = m_.vertex(t, fv[1]);
    for (int k = 0; k < 3; ++k)
      if (v[k] == x) return v[(k + 1) % 3] == y ? 0 : 1;
    return 1;
  }
  /// p lies strictly inside the diametral sphere of subsegment s (on it too when `closed`:
  /// a split point on the sphere, e.g. on the subsegment itself, splits the subsegment).
  bool seg_encroached_by(std::uint64_t s, const double* p, bool closed = false) const {
    const double* a = pt(edge_key_lo(s));
    const double* b = pt(edge_key_hi(s));
    const Vec3 pa = geom::sub(a, p), pb = geom::sub(b, p);
    const double d = geom::dot(pa, pb);
    return closed ? d <= 0 : d < 0;
  }
  bool tri_encroached_by(std::uint32_t ti, const double* p) const {
    const std::uint32_t* v = sf_.vertices(ti);
    const geom::Sphere s = geom::diametral_sphere(pt(v[0]), pt(v[1]), pt(v[2]));
    const Vec3 d = geom::sub(p, s.center.data());
    return geom::norm2(d) < s.radius * s.radius * (1 - 1e-12);
  }
  double min_dihedral_of(TetId t) const {
    return geom::tet_min_dihedral(pt(m_.vertex(t, 0)), pt(m_.vertex(t, 1)), pt(m_.vertex(t, 2)),
                                  pt(m_.vertex(t, 3)));
  }

  // --- location (locate.cpp) -----------------------------------------------------------------
  using Step = SearchStep;
  /// marked_search (mesh/traversal.hpp) from `start` with the refiner's scratch: each tet taken
  /// is passed to stop_at (true ends the search there), then each of its faces to at_face
  /// (Cross: go to the neighbour unless already reached; Stop: end the search at this tet).
  /// Returns the tet the search ended at, or kNone. `reached`, when given, receives every tet
  /// reached, start first.
  template <class StopAt, class AtFace>
  TetId search(TetId start, StopAt stop_at, AtFace at_face,
               std::vector<TetId>* reached = nullptr) const;
  TetId find_edge_tet(VertexId a, VertexId b) const;
  /// A live tet with the three vertices of surface triangle ti, or kNone.
  TetId find_triangle_tet(std::uint32_t ti) const;
  /// The two sides of surface triangle ti in the mesh: the face of find_triangle_tet(ti) that
  /// it is, and the face across (kNone when there is none); both kNone when ti is no face.
  std::array<FaceId, 2> triangle_faces(std::uint32_t ti) const;
  /// Walk from tet t towards p. `free`: across any face, stopping at the hull (the tet there
  /// is returned); else not across surface faces (kNone with *hit = the face that stopped it).
  TetId walk(TetId t, const double* p, bool free, FaceId* hit) const;
  /// A live tet near surface triangle ti (one of its vertices' tets).
  TetId tet_near(std::uint32_t ti) const;

  // --- the cavity (cavity.cpp) ---------------------------------------------------------------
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
  /// A tet on either side of ti conflicts with p (SoS, as the cavity decides): a cocircular
  /// triangle joins the facet's cavity exactly when the tetrahedralization's cavity takes it.
  bool conflicts_across(std::uint32_t ti, const double* p) const;
  /// The triangles of `facet` replaced by inserting p: the seeds and every triangle reached
  /// from them without crossing a subsegment whose circumcircle holds p (appended to `out`).
  void facet_cavity(const double* p, const std::vector<std::uint32_t>& seeds,
                    std::vector<std::uint32_t>& out) const;
  /// The cavity of p from `start`. `forced` tets join it whatever their insphere test says:
  /// the tets around a subsegment being split, the tets on both sides of the subfacets being
  /// replaced (a rounded split point can fall outside a huge circumsphere through the edge).
  /// removed_keys_ must hold the keys of the subfacets being replaced.
  void dig(const double* p, VertexId pid, TetId start, Kind kind, std::uint64_t split_seg,
           Cavity& cav, const std::vector<TetId>& forced);
  /// Tets on both sides of the replaced subfacets that are faces now (appended to forced).
  void force_replaced(const std::vector<std::uint32_t>& removed, std::vector<TetId>& forced);
  void set_removed_keys(const std::vector<std::uint32_t>& removed);
  bool in_removed(FaceId f) const {
    return !removed_keys_.empty() &&
           std::binary_search(removed_keys_.begin(), removed_keys_.end(), face_key(f));
  }
  /// The boundary of cav is a closed manifold: every edge of its boundary faces is on exactly
  /// two of them, or on one when it is in the sorted `fan_edges` (the rim of the open faces).
  /// `counted`: the table holds the edge counts already (count_boundary_edges).
  bool star_is_closed_manifold(const Cavity& cav, const std::vector<std::uint64_t>& fan_edges,
                               bool counted);
  /// The pairing table := the edges of cav's boundary faces with their numbers of faces.
  void count_boundary_edges(const Cavity& cav);

  // --- insertion (insertion.cpp) -------------------------------------------------------------
  /// Inserts p, replacing the tets of cav by the star of p and the subfacets `removed` by
  /// their fans (and subsegment split_seg by its halves when kind is Segment). Returns p's id.
  VertexId commit(const double* p, Kind kind, const Cavity& cav,
                  const std::vector<std::uint32_t>& removed, std::uint64_t split_seg,
                  double floor_h, std::int32_t apex);

  // --- splits (split_segment.cpp, split_facet.cpp, split_volume.cpp) -------------------------
  /// Results of split attempts: a point was inserted, or not (with a reason).
  /// `sliver`: the tet meets the bounds but is a sliver; its circumcentre is inserted only when
  /// admissible (encroaches nothing, crosses nothing, clears the floor), else nothing happens.
  bool split_tet(TetId t, std::string* why, bool sliver = false);
  bool split_facet(std::uint32_t ti, double floor, int depth, std::string* why);
  bool split_segment(std::uint64_t s, double floor, int depth, std::string* why);

  // --- the driver (driver.cpp) ---------------------------------------------------------------
  /// The queued tet is still live, inside, and the one that was queued (same generation).
  bool still_queued_tet(const QueueItem& item) const {
    const TetId t = item.tet;
    return t < m_.num_tet_slots() && !m_.is_deleted(t) && !is_outside(t) &&
           (tet_gen_[t] & kGenMask) == item.gen;
  }
  QueueItem queue_item(double priority, TetId t) const {
    return {priority, t, tet_gen_[t] & kGenMask, 0};
  }
  void push_tet(TetId t);
  void push_new_tets();
  /// Subfacet ti (subsegment s) is no face (edge) of the tetrahedralization: queued for
  /// recovery.
  void mark_missing(std::uint32_t ti);
  void mark_segment_missing(std::uint64_t s);
  void defer_facet(std::uint32_t ti) {
    if (ti != kNone && level_ < kMaxDeferrals) tri_queue_.push_back({ti, level_ + 1});
  }
  void fail(const std::string& reason) {
    if (!failed_) st_.restart_reason = reason;
    failed_ = true;
  }
  /// Regions again over the tets made while the surface was incomplete (flood fill bounded by
  /// surface faces; labels from the clean tets around and the sides of surface triangles).
  void relabel();
  /// The result's invariant, checked before the outside goes (crossing mode): two tets of
  /// different regions (the outside and ghosts included) meet only across surface faces, and
  /// no surface triangle is lost. False records the reason (refinement then starts over).
  bool regions_bounded_by_surface();
  void finish();

  // --- state ---------------------------------------------------------------------------------
  MeshResult& r_;
  TetMesh& m_;
  const RefineOptions& opt_;
  RefineStats& st_;
  bool crossing_ = true;
  bool full_ = false;          ///< the outside tets are present (the full tetrahedralization)
  TetMesh* handed_ = nullptr;  ///< the full tetrahedralization from mesh(), or null

  Subfacets sf_;
  Subsegments segs_;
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

  // Sizing.
  std::vector<double> h_;           ///< per vertex: inherited initial local spacing
  std::vector<std::int32_t> apex_;  ///< per vertex: small angle within whose reach it lies, or -1
  /// Per vertex: the target edge length (RefineOptions::vertex_size; +inf where none), new
  /// vertices interpolate it from the element they split (next_size_).
  std::vector<double> size_;
  bool sized_ = false;
  /// badness() depends on more than the tet's vertices: volume bounds or size targets.
  bool badness_needs_region_ = true;
  double next_size_ = std::numeric_limits<double>::infinity();
  std::vector<double> input_angle_;  ///< per vertex: smallest input angle (initial vertices)
  std::vector<SmallAngle> small_angles_;
  std::unordered_map<std::int32_t, double> region_max_volume_;
  std::size_t initial_vertices_ = 0;

  // Queues.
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
  std::vector<TetId> new_tets_;
  std::vector<TriKey> removed_keys_;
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
  std::vector<std::pair<TriKey, std::uint32_t>> commit_new_keys_;
  std::vector<std::uint8_t> commit_key_found_;
  std::vector<TriKey> commit_replaced_;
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
  // Scratch buffers of search() (searches do not nest).
  mutable std::vector<TetId> search_stack_, search_seen_;
  /// Why the split of a bad tet failed, by its sorted vertices: an index into reason_texts_.
  TetIndex reasons_;
  std::vector<std::string> reason_texts_;
  std::size_t inserted_ = 0;
  static constexpr std::size_t kNoBudget = ~std::size_t{0};
  std::size_t sliver_budget_ = kNoBudget;
};

template <class StopAt, class AtFace>
TetId Refiner::search(TetId start, StopAt stop_at, AtFace at_face,
                      std::vector<TetId>* reached) const {
  return marked_search(m_, start, stop_at, at_face, search_stack_,
                       reached ? *reached : search_seen_);
}

}  // namespace delmesh::refine_detail
