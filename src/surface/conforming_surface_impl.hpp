#pragma once
/// \file
/// Private pieces of the conforming Delaunay surface (conforming_*.cpp): the planar patches, the
/// subsegments of the feature edges, and the algorithm's state (Conformer), whose operations
/// are defined one file each: setup of the patches (conforming_patches.cpp), their
/// triangulation (conforming_triangulate.cpp) and facet lookup (conforming_facet_locator.cpp),
/// subsegment splits (conforming_subsegment_split.cpp), facet points
/// (conforming_facet_points.cpp), the local pass (conforming_local_pass.cpp), the exact rounds
/// (conforming_exact_rounds.cpp), and the entry point (conforming_surface.cpp).

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/surface/cdt2d.hpp"
#include "delmesh/surface/conforming_surface.hpp"
#include "surface/point_grid.hpp"

namespace delmesh::conforming {

inline constexpr u32 kNo = surface::kNoIndex;
/// High bit of a patch's subsegment entry: the subsegment toggles inside/outside parity.
inline constexpr u32 kToggleBit = 0x80000000u;

/// The orthonormal frame of a tilted patch's plane: xy = ((p - origin)·e1, (p - origin)·e2),
/// rounded.
struct Frame {
  std::array<double, 3> origin{0, 0, 0}, e1{1, 0, 0}, e2{0, 1, 0};
};

/// How a patch maps 3D points to its 2D plane.
struct Projection {
  /// Near-flat or tilted patch (`general`): its Frame, an index into the frames of the patches.
  u32 frame = kNo;
  /// Exact projection: drop coordinate `axis`, keep ((axis+1)%3, (axis+2)%3).
  int axis = 2;
  bool general = false;
  /// True when counterclockwise in 2D is clockwise around the patch's reference normal.
  bool flip = false;

  /// `frames` holds the Frame of a general projection.
  void apply(const std::vector<Frame>& frames, const double* p, double* xy) const {
    if (!general) {
      xy[0] = p[(axis + 1) % 3];
      xy[1] = p[(axis + 2) % 3];
      return;
    }
    const Frame& f = frames[frame];
    const double d[3] = {p[0] - f.origin[0], p[1] - f.origin[1], p[2] - f.origin[2]};
    xy[0] = d[0] * f.e1[0] + d[1] * f.e1[1] + d[2] * f.e1[2];
    xy[1] = d[0] * f.e2[0] + d[1] * f.e2[1] + d[2] * f.e2[2];
  }
};

/// The input triangles of a patch of several facets and a grid over them, to find the facet
/// of each output triangle.
struct FacetLocator {
  std::vector<u32> in_tri, in_tri_facet;
  std::vector<double> in_xy;  ///< the input triangles' projected corners, 6 per triangle
  // Uniform 2D grid (CSR): per cell the input triangles meeting it.
  double lo[2] = {0, 0}, inv = 1;
  int dims[2] = {1, 1};
  std::vector<u32> start, ids;
};

/// The last local test of a triangle: its circumcentre and radius, and when it was found Safe
/// (`since` = the number of points then, else kNo), the stage that decided: 0 the empty
/// circumball, 1 the k = 1 ball, 2 the wide search with its sphere centre offset `s` along the
/// unit normal.
struct SafeMemo {
  std::array<double, 3> cc{0, 0, 0};
  double r = 0;
  double s = 0;
  u32 since = kNo;
  int stage = 3;
};

/// A planar patch: facets triangulated together. Triangles use cdt2d's local numbering
/// (counterclockwise in the projection; edge e opposite vertex e; adjacency 3t'+e'). One per
/// patch, so kept small (most patches are one input triangle).
struct Patch {
  std::vector<u32> facets;
  Projection proj;
  u32 holes = kNo;        ///< holes mode with hole points: its projected seeds (an index), else kNo
  std::vector<u32> segs;  ///< subsegment ids, kToggleBit when crossing it flips parity
  std::vector<u32> points;  ///< vertices of the facets and interior points (input, extra, Steiner)
  // Current triangulation.
  std::vector<u32> tri;   ///< 3 per triangle, global point ids
  std::vector<u32> adj;   ///< 3 per triangle, 3t'+e' or kNo
  std::vector<u32> tseg;  ///< 3 per triangle, subsegment id on that edge or kNo
  std::vector<u32> tri_facet;
  std::vector<SafeMemo> memo;  ///< per triangle, the last local test (kept for triangles a
                               ///< re-triangulation keeps)
  std::array<double, 3> reach_lo{0, 0, 0}, reach_hi{0, 0, 0};
  std::size_t steiner = 0;  ///< facet Steiner points inserted into this patch
  u32 locator = kNo;        ///< its FacetLocator (more than one facet), else kNo
  /// One facet with several polygons or hole points: cdt2d's hole seeds decide the region.
  /// Otherwise the region is found by parity of patch-boundary crossings.
  bool holes_mode = false;
  bool dirty = true;
  /// Every triangle passed the local test and no point was added near it since: the local
  /// pass skips the patch. `reach` bounds the balls the test looked into.
  bool checked = false;
};

/// A piece of a feature edge between two consecutive points on it.
struct Subseg {
  u32 u = kNo, v = kNo;
  u32 edge = kNo;  ///< feature edge it belongs to
};

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

inline std::uint64_t edge_key(u32 a, u32 b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

/// "(x, y, z)" with every digit, for messages.
std::string point_text(const double* p);

/// Verdict of the local (floating-point) test on a triangle.
enum class Local { Safe, Unsafe, Unknown };

/// The algorithm's state; one instance per conforming_surface() call.
class Conformer {
 public:
  Conformer(const Plc& plc, const ConformingOptions& options, ConformingSurface& out)
      : plc_(plc), opt_(options), out_(out), xyz_(out.points) {}

  void run();

 private:
  // setup
  void init_points();
  void build_patches();
  bool facet_triple(u32 f, std::array<u32, 3>& t) const;
  bool exactly_coplanar(u32 f, u32 g) const;
  std::array<double, 3> make_patch_projection(Patch& p);
  void make_input_triangles(const Patch& p, FacetLocator& loc);
  // triangulation
  void triangulate(u32 pid);
  void carry_memos(Patch& p);
  void carry_facets(Patch& p);
  void triangulate_dirty();
  void assign_facets(Patch& p, std::size_t first_tri);
  void build_locator(const Patch& p, FacetLocator& loc);
  u32 locate_facet(const Patch& p, const double* xy) const;
  // points and splits
  u32 add_point(const double* p, SurfacePointKind kind);
  void split_subseg(u32 s);
  void apply_splits(std::vector<u32>& subsegs);
  void check_limit();
  void xy_of(const Patch& p, u32 v, double* xy) const {
    p.proj.apply(frames_, &xyz_[3 * std::size_t(v)], xy);
  }
  // local pass
  void rebuild_grids();
  bool subseg_encroached(u32 s) const;
  Local triangle_safe(u32 a, u32 b, u32 c, SafeMemo& memo) const;
  bool memo_still_safe(const u32* v, const SafeMemo& m) const;
  void insert_facet_points(const std::vector<std::pair<u32, u32>>& candidates,
                           std::vector<u32>& splits);
  u32 walk(const Patch& p, u32 t, const double* target, u32& crossed) const;
  bool adopt_extra_point(u32 pid, u32 t);
  bool batch_point_near(u32 pid, u32 t, const double* cc) const;
  void local_pass();
  // exact rounds
  void build_vertex_tets(const TetMesh& m);
  bool is_edge(u32 a, u32 b) const;
  bool is_face(u32 a, u32 b, u32 c) const;
  u32 face_of(u32 a, u32 b, u32 c) const;
  bool try_flip(u32 pid, u32 t, u32 e);
  void exact_rounds();
  void write_output();
  std::string concentration() const;

  const Plc& plc_;
  const ConformingOptions& opt_;
  ConformingSurface& out_;
  std::vector<double>& xyz_;

  std::vector<Patch> patches_;
  std::vector<Frame> frames_;  ///< of the general projections
  // Projected hole seeds of the holes-mode patches with holes (CSR; Patch::holes).
  std::vector<double> hole_xy_;
  std::vector<std::size_t> hole_start_{0};
  std::vector<FacetLocator> locators_;
  std::vector<u32> facet_patch_;
  std::vector<Subseg> subs_;
  // feature edges: endpoints and the patches using them (CSR, kToggleBit on patch ids)
  std::vector<u32> edge_ends_;
  std::vector<u32> edge_patch_start_, edge_patch_;
  std::vector<u32> edge_splits_;
  std::vector<char> edge_gabriel_;
  std::vector<char> adopted_;  ///< per kept extra point: a vertex of some patch
  std::vector<std::array<u32, 3>> facet_triples_;
  std::vector<char> facet_has_triple_;

  // scratch
  std::vector<u32> stamp_, local_;
  std::vector<u32> tri_g_, tri_segs_, tri_stack_, tri_renum_;  // triangulate()
  std::vector<char> used_;                                     // insert_facet_points()
  std::vector<u32> used_first_, used_stack_, batch_first_;
  std::vector<double> tri_xy_;
  std::vector<char> tri_keep_;
  std::vector<signed char> tri_state_;
  surface::Cdt2dResult tri_cdt_;
  std::vector<u32> old_tri_;  // carry_memos(), carry_facets()
  std::vector<u32> old_tri_facet_;
  std::vector<SafeMemo> old_memo_;
  struct OldKey {
    std::uint64_t k;
    u32 c, index;
  };
  std::vector<OldKey> old_keys_;
  u32 stamp_now_ = 0;

  // local pass structures
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0};
  PointGrid grid_;
  std::size_t grid_points_ = ~std::size_t(0);
  // subsegment grid: same cells as a PointGrid over subsegment midpoints, radius bound
  PointGrid seg_grid_;
  std::vector<double> seg_mid_;
  double max_seg_radius_ = 0;

  // exact rounds
  std::vector<u32> vt_start_, vt_tets_;
  const TetMesh* dt_ = nullptr;

  std::size_t steiner_ = 0;
  std::size_t iterations_ = 0;
  std::size_t checked_points_ = 0;  ///< points that existed at the last local test
  std::size_t steiner_limit_ = 0;   ///< max_steiner_points, or the automatic limit
  /// The points added since the last test (coordinates) and a grid over them.
  std::vector<double> new_xyz_;
  PointGrid new_grid_;
  double new_lo_[3] = {0, 0, 0}, new_hi_[3] = {0, 0, 0};
  /// Calls f(coordinates) for the new points possibly in the box [lo, hi], until f returns
  /// false.
  template <class F>
  void visit_new_points(const double* lo, const double* hi, F&& f) const {
    new_grid_.visit_box(lo, hi, [&](u32 j) { return f(&new_xyz_[3 * std::size_t(j)]); });
  }
};

}  // namespace delmesh::conforming
