/// \file
/// Conforming Delaunay surface: patches, their 2D triangulations, a local floating-point
/// encroachment pass, then exact rounds against the Delaunay tetrahedralization of all points.
/// See include/delmesh/surface/conforming_surface.hpp and docs/surface.md.

#include "delmesh/surface/conforming_surface.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <utility>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/surface/facet_triangulation.hpp"
#include "surface/cdt2d_impl.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh {
namespace conforming {
namespace {

using Clock = std::chrono::steady_clock;

/// Verdict of the local (floating-point) test on a triangle.
enum class Local { Safe, Unsafe, Unknown };

/// Largest centre offset (in circumradii) the local triangle test tries.
constexpr double kWideSearch = 8;
/// Patches whose tests passed are skipped while at most this many points were added since.
constexpr std::size_t kFewNewPoints = 512;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::uint64_t edge_key(u32 a, u32 b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}

std::string point_text(const double* p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", p[0], p[1], p[2]);
  return buf;
}


struct UnionFind {
  std::vector<u32> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  u32 find(u32 x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(u32 a, u32 b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

/// One use of an edge by a facet's loop.
struct EdgeUse {
  std::uint64_t key;
  u32 facet;
  bool forward;  ///< the loop runs from the smaller index to the larger one
};

}  // namespace

// --- PointGrid --------------------------------------------------------------------------------

void PointGrid::reserve(std::size_t points) {
  // build() makes at most 2 n + 64 cells.
  start_.reserve(2 * points + 65);
  fill_.reserve(2 * points + 65);
  ids_.reserve(points);
  cell_of_.reserve(points);
}

void PointGrid::build(const std::vector<double>& xyz, const double lo[3], const double hi[3]) {
  n_ = xyz.size() / 3;
  double ext[3];
  double max_ext = 0;
  for (int k = 0; k < 3; ++k) {
    lo_[k] = lo[k];
    ext[k] = hi[k] - lo[k];
    max_ext = std::max(max_ext, ext[k]);
  }
  if (!(max_ext > 0)) max_ext = 1;
  const double target = 2.0 * double(std::max<std::size_t>(n_, 1)) + 64;
  const double vol = std::max(ext[0], 1e-9 * max_ext) * std::max(ext[1], 1e-9 * max_ext) *
                     std::max(ext[2], 1e-9 * max_ext);
  double h = std::cbrt(vol / target);
  for (;;) {
    double cells = 1;
    for (int k = 0; k < 3; ++k) cells *= std::floor(ext[k] / h) + 1;
    if (cells <= target) break;
    h *= 1.25;
  }
  inv_h_ = 1 / h;
  for (int k = 0; k < 3; ++k) dims_[k] = int(std::floor(ext[k] / h)) + 1;
  const std::size_t cells = std::size_t(dims_[0]) * dims_[1] * dims_[2];
  start_.assign(cells + 1, 0);
  std::vector<u32>& cell_of = cell_of_;
  cell_of.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) {
    const double* p = &xyz[3 * i];
    const std::size_t c =
        (std::size_t(cell_coord(p[2], 2)) * dims_[1] + cell_coord(p[1], 1)) * dims_[0] +
        cell_coord(p[0], 0);
    cell_of[i] = u32(c);
    ++start_[c + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  ids_.resize(n_);
  std::vector<u32>& fill = fill_;
  fill.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n_; ++i) ids_[fill[cell_of[i]]++] = u32(i);
}

namespace {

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
  std::vector<char> used_;                      // insert_facet_points()
  std::vector<u32> used_first_, used_stack_;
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

// --- setup ------------------------------------------------------------------------------------

void Conformer::init_points() {
  xyz_ = plc_.points;
  const std::size_t n = plc_.num_points();
  out_.num_input_points = n;
  out_.point_kind.assign(n, SurfacePointKind::Input);
  const std::size_t ne = plc_.num_extra_points();
  out_.extra_vertex.assign(ne, kNo);
  if (ne > 0) {
    std::map<std::array<double, 3>, u32> seen;
    for (std::size_t i = 0; i < n; ++i) {
      seen.emplace(std::array<double, 3>{xyz_[3 * i], xyz_[3 * i + 1], xyz_[3 * i + 2]}, u32(i));
    }
    for (std::size_t e = 0; e < ne; ++e) {
      const double* p = &plc_.extra_points[3 * e];
      for (int k = 0; k < 3; ++k) {
        if (!geom::coordinate_in_range(p[k])) {
          throw ConformingError("conforming_surface: extra point " + std::to_string(e) + " " +
                                point_text(p) +
                                " is not finite or outside the exact range of the predicates");
        }
      }
      auto [it, inserted] =
          seen.emplace(std::array<double, 3>{p[0], p[1], p[2]}, u32(xyz_.size() / 3));
      if (inserted) {
        xyz_.insert(xyz_.end(), p, p + 3);
        out_.point_kind.push_back(SurfacePointKind::Extra);
        ++out_.num_extra_points;
      }
      out_.extra_vertex[e] = it->second;
    }
  }
  for (int k = 0; k < 3; ++k) lo_[k] = hi_[k] = xyz_.empty() ? 0 : xyz_[k];
  for (std::size_t i = 0; i < xyz_.size() / 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo_[k] = std::min(lo_[k], xyz_[3 * i + k]);
      hi_[k] = std::max(hi_[k], xyz_[3 * i + k]);
    }
  }
  // Room for the Steiner points (typically a fraction of the input's): reserved address space
  // is touched only when used, where growth by doubling would copy into fresh pages.
  const std::size_t room = 2 * (xyz_.size() / 3) + 4096;
  xyz_.reserve(3 * room);
  out_.point_kind.reserve(room);
  stamp_.reserve(room);
  local_.reserve(room);
  stamp_.assign(xyz_.size() / 3, 0);
  local_.assign(xyz_.size() / 3, 0);
  // The local pass rebuilds its grids as points are added (address space only: pages are
  // touched when used).
  grid_.reserve(room);
  new_grid_.reserve(room);
  new_xyz_.reserve(3 * room);
  adopted_.assign(out_.num_extra_points, 0);
}

bool Conformer::facet_triple(u32 f, std::array<u32, 3>& t) const {
  if (plc_.facet_num_polygons(f) == 0) return false;
  const auto loop = plc_.polygon(plc_.facet_first_polygon(f));
  if (loop.size() < 3) return false;
  auto pt = [&](u32 v) { return &xyz_[3 * std::size_t(v)]; };
  const u32 a = loop[0];
  u32 b = a;
  double best = -1;
  for (u32 v : loop) {
    const double d = geom::norm2(geom::sub(pt(v), pt(a)));
    if (d > best) best = d, b = v;
  }
  u32 c = a;
  best = -1;
  for (u32 v : loop) {
    const double d = geom::norm2(geom::cross(geom::sub(pt(b), pt(a)), geom::sub(pt(v), pt(a))));
    if (d > best) best = d, c = v;
  }
  // Exactly non-collinear: some coordinate projection of abc has non-zero area.
  for (int k = 0; k < 3; ++k) {
    const double pa[2] = {pt(a)[(k + 1) % 3], pt(a)[(k + 2) % 3]};
    const double pb[2] = {pt(b)[(k + 1) % 3], pt(b)[(k + 2) % 3]};
    const double pc[2] = {pt(c)[(k + 1) % 3], pt(c)[(k + 2) % 3]};
    if (geom::orient2d(pa, pb, pc) != Sign::Zero) {
      t = {a, b, c};
      return true;
    }
  }
  return false;
}

bool Conformer::exactly_coplanar(u32 f, u32 g) const {
  auto pt = [&](u32 v) { return &xyz_[3 * std::size_t(v)]; };
  for (int pass = 0; pass < 2; ++pass) {
    const u32 a = pass == 0 ? f : g, b = pass == 0 ? g : f;
    const auto& t = facet_triples_[a];
    for (u32 v : plc_.polygon(plc_.facet_first_polygon(b))) {
      // Zeros need the predicate's exact stage: the trivial ones (a vertex of the triple, or
      // an axis-aligned plane) are skipped.
      if (v == t[0] || v == t[1] || v == t[2]) continue;
      const double *p0 = pt(t[0]), *p1 = pt(t[1]), *p2 = pt(t[2]), *q = pt(v);
      bool flat = false;
      for (int k = 0; k < 3; ++k) {
        flat = flat || (p0[k] == p1[k] && p0[k] == p2[k] && p0[k] == q[k]);
      }
      if (!flat && geom::orient3d(p0, p1, p2, q) != Sign::Zero) return false;
    }
  }
  return true;
}

std::array<double, 3> Conformer::make_patch_projection(Patch& p) {
  std::array<double, 3> n{0, 0, 0};
  if (p.holes_mode) {
    // The loop of largest Newell area is the reference (facet_triangulation.hpp's rule).
    const u32 f = p.facets[0];
    double best = -1;
    for (std::size_t q = plc_.facet_first_polygon(f);
         q < plc_.facet_first_polygon(f) + plc_.facet_num_polygons(f); ++q) {
      const auto m = surface::newell_normal(xyz_, plc_.polygon(q));
      const double l = geom::norm2(m);
      if (l > best) best = l, n = m;
    }
  } else {
    for (u32 f : p.facets) {
      const auto m = surface::newell_normal(xyz_, plc_.polygon(plc_.facet_first_polygon(f)));
      for (int k = 0; k < 3; ++k) n[k] += m[k];
    }
  }
  // Dropping a coordinate is exact but an isometry only for axis-aligned planes; elsewhere it
  // would stretch circles into ellipses, and the 2D Delaunay triangulation would not be the
  // Delaunay triangulation of the plane. Tilted patches use an orthonormal frame (rounded).
  const int zeros = (n[0] == 0) + (n[1] == 0) + (n[2] == 0);
  if (zeros != 2) p.proj.general = true;
  if (!p.proj.general) {
    int k = 0;
    for (int c = 1; c < 3; ++c) {
      if (std::abs(n[c]) > std::abs(n[k])) k = c;
    }
    p.proj.axis = k;
    p.proj.flip = n[k] < 0;
  } else {
    const double len = geom::norm(n);
    const geom::Vec3 u = {n[0] / len, n[1] / len, n[2] / len};
    int k = 0;
    for (int c = 1; c < 3; ++c) {
      if (std::abs(u[c]) < std::abs(u[k])) k = c;
    }
    geom::Vec3 axis{0, 0, 0};
    axis[k] = 1;
    geom::Vec3 e1 = geom::cross(axis, u);
    e1 = geom::scale(e1, 1 / geom::norm(e1));
    const geom::Vec3 e2 = geom::cross(u, e1);
    const u32 v0 = plc_.polygon(plc_.facet_first_polygon(p.facets[0]))[0];
    Frame f;
    f.e1 = e1;
    f.e2 = e2;
    f.origin = {xyz_[3 * std::size_t(v0)], xyz_[3 * std::size_t(v0) + 1],
                xyz_[3 * std::size_t(v0) + 2]};
    p.proj.frame = u32(frames_.size());
    frames_.push_back(f);
    p.proj.flip = false;
  }
  return n;
}

void Conformer::make_input_triangles(const Patch& p, FacetLocator& loc) {
  loc.in_tri.reserve(3 * p.facets.size());  // exact when the facets are triangles
  loc.in_tri_facet.reserve(p.facets.size());
  for (u32 f : p.facets) {
    const std::size_t q = plc_.facet_first_polygon(f);
    const auto loop = plc_.polygon(q);
    if (loop.size() == 3) {
      loc.in_tri.insert(loc.in_tri.end(), loop.begin(), loop.end());
      loc.in_tri_facet.push_back(f);
      continue;
    }
    try {
      const auto ft = surface::triangulate_facet(
          xyz_, plc_.polygon_vertices, std::span<const u32>(plc_.polygon_offsets.data() + q, 2));
      loc.in_tri.insert(loc.in_tri.end(), ft.triangles.begin(), ft.triangles.end());
      loc.in_tri_facet.insert(loc.in_tri_facet.end(), ft.triangles.size() / 3, f);
    } catch (const surface::FacetError& e) {
      throw ConformingError("conforming_surface: facet " + std::to_string(f) +
                            " cannot be triangulated: " + e.what());
    }
  }
}

void Conformer::build_patches() {
  const std::size_t nf = plc_.num_facets();
  // Every loop edge of every facet (at most one per polygon vertex).
  std::vector<EdgeUse> uses;
  uses.reserve(plc_.polygon_vertices.size());
  for (std::size_t f = 0; f < nf; ++f) {
    for (std::size_t q = plc_.facet_first_polygon(f);
         q < plc_.facet_first_polygon(f) + plc_.facet_num_polygons(f); ++q) {
      const auto l = plc_.polygon(q);
      const std::size_t edges = l.size() >= 3 ? l.size() : (l.size() == 2 ? 1 : 0);
      for (std::size_t i = 0; i < edges; ++i) {
        const u32 a = l[i], b = l[(i + 1) % l.size()];
        if (a == b) continue;
        uses.push_back({edge_key(a, b), u32(f), a < b});
      }
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.key != y.key ? x.key < y.key : x.facet < y.facet;
  });
  std::vector<std::uint64_t> seg_keys;
  for (std::size_t s = 0; s < plc_.num_segments(); ++s) {
    const u32 a = plc_.segments[2 * s], b = plc_.segments[2 * s + 1];
    if (a != b) seg_keys.push_back(edge_key(a, b));
  }
  std::sort(seg_keys.begin(), seg_keys.end());
  seg_keys.erase(std::unique(seg_keys.begin(), seg_keys.end()), seg_keys.end());
  auto is_segment = [&](std::uint64_t k) {
    return std::binary_search(seg_keys.begin(), seg_keys.end(), k);
  };

  facet_triples_.assign(nf, {0, 0, 0});
  facet_has_triple_.assign(nf, 0);
  std::vector<char> joinable(nf, 0);
  const double angle = opt_.feature_angle_degrees;
  // Facet normals serve only the feature angle's joins and their projection test.
  std::vector<std::array<double, 3>> fnormal(angle > 0 ? nf : 0);
  for (std::size_t f = 0; f < nf; ++f) {
    facet_has_triple_[f] = facet_triple(u32(f), facet_triples_[f]);
    joinable[f] =
        plc_.facet_num_polygons(f) == 1 && plc_.facet_num_holes(f) == 0 && facet_has_triple_[f];
    if (angle > 0 && plc_.facet_num_polygons(f) > 0) {
      fnormal[f] = surface::newell_normal(xyz_, plc_.polygon(plc_.facet_first_polygon(f)));
    }
  }
  const double cos_angle = std::cos(angle * 3.14159265358979323846 / 180);

  // Join edges: exactly two facets, both joinable, equal markers, not an input segment,
  // consistently oriented, coplanar (exactly, or within the feature angle).
  UnionFind exact(nf), near(nf);
  std::vector<char> join(uses.size(), 0);  // per first use of a group
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    if (j - i == 2) {
      const EdgeUse& x = uses[i];
      const EdgeUse& y = uses[i + 1];
      const u32 f = x.facet, g = y.facet;
      if (f != g && joinable[f] && joinable[g] && plc_.facet_markers[f] == plc_.facet_markers[g] &&
          !is_segment(x.key) && x.forward != y.forward) {
        if (exactly_coplanar(f, g)) {
          exact.unite(f, g);
          near.unite(f, g);
          join[i] = 1;
        } else if (angle > 0) {
          const auto& nf_ = fnormal[f];
          const auto& ng = fnormal[g];
          const double d = geom::dot(nf_, ng);
          if (d > 0 && d >= cos_angle * geom::norm(nf_) * geom::norm(ng)) {
            near.unite(f, g);
            join[i] = 2;
          }
        }
      }
    }
    i = j;
  }

  // Components of near; a near-flat component that fails the projection test falls back to
  // its exact components.
  // The components as lists of facets by root, in facet order (CSR: one array, not one
  // vector per facet).
  std::vector<u32> comp_start(nf + 1, 0), comp_facets;
  for (std::size_t f = 0; f < nf; ++f) {
    if (plc_.facet_num_polygons(f) == 0) continue;
    ++comp_start[near.find(u32(f)) + 1];
  }
  for (std::size_t r = 0; r < nf; ++r) comp_start[r + 1] += comp_start[r];
  comp_facets.resize(comp_start[nf]);
  {
    std::vector<u32> fill(comp_start.begin(), comp_start.end() - 1);
    for (std::size_t f = 0; f < nf; ++f) {
      if (plc_.facet_num_polygons(f) == 0) continue;
      comp_facets[fill[near.find(u32(f))]++] = u32(f);
    }
  }
  auto comp = [&](std::size_t r) {
    return std::vector<u32>(comp_facets.begin() + comp_start[r],
                            comp_facets.begin() + comp_start[r + 1]);
  };
  auto comp_size = [&](std::size_t r) { return std::size_t(comp_start[r + 1] - comp_start[r]); };
  facet_patch_.assign(nf, kNo);
  auto new_patch = [&](std::vector<u32> facets, bool general) {
    Patch p;
    p.facets = std::move(facets);
    p.holes_mode = p.facets.size() == 1 && !joinable[p.facets[0]];
    p.proj.general = general;
    make_patch_projection(p);
    if (p.facets.size() > 1) {
      FacetLocator loc;
      make_input_triangles(p, loc);
      build_locator(p, loc);
      p.locator = u32(locators_.size());
      locators_.push_back(std::move(loc));
    }
    const u32 pid = u32(patches_.size());
    for (u32 f : p.facets) facet_patch_[f] = pid;
    patches_.push_back(std::move(p));
  };
  // One allocation for the patches (fresh pages are expensive): one per component, more only
  // when a near-flat component falls back to its exact parts.
  std::size_t components = 0, multi = 0;
  for (std::size_t r = 0; r < nf; ++r) components += comp_size(r) > 0, multi += comp_size(r) > 1;
  patches_.reserve(components);
  locators_.reserve(multi);
  frames_.reserve(components + multi);  // a frame per patch at most, and per near-flat trial
  for (std::size_t r = 0; r < nf; ++r) {
    if (comp_size(r) == 0) continue;
    bool general = false;
    if (comp_size(r) > 1) {
      const u32 first = comp_facets[comp_start[r]];
      for (u32 k = comp_start[r]; k < comp_start[r + 1]; ++k) {
        if (exact.find(comp_facets[k]) != exact.find(first)) general = true;
      }
    }
    if (!general) {
      new_patch(comp(r), false);
      continue;
    }
    // Near-flat: every facet within the angle of the average normal, and every input triangle
    // keeps its orientation in the projection (so the projection is injective).
    Patch trial;
    trial.facets = comp(r);
    trial.proj.general = true;
    const auto normal = make_patch_projection(trial);
    FacetLocator trial_loc;
    make_input_triangles(trial, trial_loc);
    bool ok = true;
    for (u32 f : trial.facets) {
      const auto& m = fnormal[f];
      if (geom::dot(m, normal) < cos_angle * geom::norm(m) * geom::norm(normal)) {
        ok = false;
      }
    }
    for (std::size_t t = 0; ok && 3 * t < trial_loc.in_tri.size(); ++t) {
      double a[2], b[2], c[2];
      xy_of(trial, trial_loc.in_tri[3 * t], a);
      xy_of(trial, trial_loc.in_tri[3 * t + 1], b);
      xy_of(trial, trial_loc.in_tri[3 * t + 2], c);
      if (geom::orient2d(a, b, c) != Sign::Positive) ok = false;
    }
    if (ok) {
      new_patch(std::move(trial.facets), true);
      continue;
    }
    std::map<u32, std::vector<u32>> sub;
    for (u32 f : trial.facets) sub[exact.find(f)].push_back(f);
    for (auto& [root, facets] : sub) new_patch(std::move(facets), false);
  }

  // Feature edges: every edge group that is not a join edge inside one patch. The arrays get
  // room for one edge per group (and the subsegments for the splits to come) at once.
  {
    std::size_t groups = 0;
    for (std::size_t i = 0; i < uses.size(); ++i) groups += i == 0 || uses[i].key != uses[i - 1].key;
    groups += seg_keys.size();
    edge_ends_.reserve(2 * groups);
    edge_splits_.reserve(groups);
    edge_patch_start_.reserve(groups + 1);
    edge_patch_.reserve(uses.size() + seg_keys.size());
    subs_.reserve(groups + (xyz_.capacity() - xyz_.size()) / 3);
  }
  edge_patch_start_.push_back(0);
  std::vector<std::pair<u32, u32>> pc;  // per edge: patches with the parity of their facets
  auto add_edge = [&](u32 a, u32 b) {
    edge_ends_.push_back(std::min(a, b));
    edge_ends_.push_back(std::max(a, b));
    subs_.push_back({std::min(a, b), std::max(a, b), u32(edge_ends_.size() / 2 - 1)});
    edge_splits_.push_back(0);
  };
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    const bool joined =
        join[i] != 0 && facet_patch_[uses[i].facet] == facet_patch_[uses[i + 1].facet];
    if (!joined) {
      const u32 a = u32(uses[i].key >> 32), b = u32(uses[i].key & 0xFFFFFFFFu);
      add_edge(a, b);
      // patches with the parity of their facets on this edge
      pc.clear();
      for (std::size_t k = i; k < j; ++k) {
        const u32 pid = facet_patch_[uses[k].facet];
        if (pid == kNo) continue;
        auto it = std::find_if(pc.begin(), pc.end(), [&](auto& e) { return e.first == pid; });
        if (it == pc.end()) {
          pc.push_back({pid, 1});
        } else {
          ++it->second;
        }
      }
      for (auto& [pid, count] : pc) edge_patch_.push_back(pid | (count % 2 ? kToggleBit : 0));
      edge_patch_start_.push_back(u32(edge_patch_.size()));
    }
    i = j;
  }
  // Input segments that are no loop edge: free feature edges, constraints of every patch that
  // has both their endpoints as vertices.
  std::vector<std::pair<u32, u32>> vertex_patch;
  for (u32 pid = 0; pid < patches_.size(); ++pid) {
    std::vector<u32> vs;
    std::size_t uses_of_vertices = 0;
    for (u32 f : patches_[pid].facets) {
      for (std::size_t q = plc_.facet_first_polygon(f);
           q < plc_.facet_first_polygon(f) + plc_.facet_num_polygons(f); ++q) {
        uses_of_vertices += plc_.polygon(q).size();
      }
    }
    vs.reserve(uses_of_vertices);  // one allocation
    for (u32 f : patches_[pid].facets) {
      for (std::size_t q = plc_.facet_first_polygon(f);
           q < plc_.facet_first_polygon(f) + plc_.facet_num_polygons(f); ++q) {
        for (u32 v : plc_.polygon(q)) vs.push_back(v);
      }
    }
    std::sort(vs.begin(), vs.end());
    vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
    if (!seg_keys.empty()) {  // only free segments look their patches up
      for (u32 v : vs) vertex_patch.push_back({v, pid});
    }
    patches_[pid].points = std::move(vs);
  }
  std::sort(vertex_patch.begin(), vertex_patch.end());
  for (std::uint64_t k : seg_keys) {
    auto it = std::lower_bound(uses.begin(), uses.end(), k,
                               [](const EdgeUse& u, std::uint64_t key) { return u.key < key; });
    if (it != uses.end() && it->key == k) continue;
    const u32 a = u32(k >> 32), b = u32(k & 0xFFFFFFFFu);
    add_edge(a, b);
    auto range = [&](u32 v) {
      return std::equal_range(vertex_patch.begin(), vertex_patch.end(), std::pair<u32, u32>{v, 0},
                              [](const auto& x, const auto& y) { return x.first < y.first; });
    };
    auto [a0, a1] = range(a);
    auto [b0, b1] = range(b);
    for (auto x = a0; x != a1; ++x) {
      for (auto y = b0; y != b1; ++y) {
        if (x->second == y->second) edge_patch_.push_back(x->second);
      }
    }
    edge_patch_start_.push_back(u32(edge_patch_.size()));
  }
  {
    // Each patch's list in one allocation (with room for a few splits).
    std::vector<u32> count(patches_.size(), 0);
    for (u32 k : edge_patch_) ++count[k & ~kToggleBit];
    for (u32 pid = 0; pid < patches_.size(); ++pid) patches_[pid].segs.reserve(count[pid] + 2);
  }
  for (u32 e = 0; e + 1 < edge_patch_start_.size(); ++e) {
    for (u32 k = edge_patch_start_[e]; k < edge_patch_start_[e + 1]; ++k) {
      const u32 pid = edge_patch_[k] & ~kToggleBit;
      patches_[pid].segs.push_back(e | (edge_patch_[k] & kToggleBit));  // subseg e = edge e
    }
  }
  for (auto& p : patches_) {
    if (!p.holes_mode) continue;
    const u32 f = p.facets[0];
    if (plc_.facet_num_holes(f) == 0) continue;
    for (std::size_t h = 0; h < plc_.facet_num_holes(f); ++h) {
      double xy[2];
      p.proj.apply(frames_, plc_.facet_hole(f, h), xy);
      hole_xy_.insert(hole_xy_.end(), xy, xy + 2);
    }
    p.holes = u32(hole_start_.size() - 1);
    hole_start_.push_back(hole_xy_.size());
  }
  // Feature edges that must be Gabriel in the local pass: the free segments (no triangle
  // brings them).
  edge_gabriel_.assign(edge_ends_.size() / 2, 0);
  for (u32 e = 0; e + 1 < edge_patch_start_.size(); ++e) {
    edge_gabriel_[e] = edge_patch_start_[e] == edge_patch_start_[e + 1];
  }
  out_.stats.patches = patches_.size();
  out_.stats.feature_edges = edge_ends_.size() / 2;
  // Subsegments: one more per segment split, at most one per point the arrays have room for.
  const std::size_t subs_room = subs_.size() + (xyz_.capacity() - xyz_.size()) / 3;
  seg_grid_.reserve(subs_room);
  seg_mid_.reserve(3 * subs_room);
}

// --- triangulation ----------------------------------------------------------------------------

void Conformer::carry_memos(Patch& p) {
  const std::size_t nt = p.tri.size() / 3, old = old_memo_.size();
  p.memo.assign(nt, SafeMemo{});
  if (old == 0) return;
  // Safe verdicts of triangles that are still there (same vertices in the same order, so the
  // same test): the verdict depends on the points, not on the rest of the triangulation.
  auto key = [](const u32* v) { return (std::uint64_t(v[0]) << 32) | v[1]; };
  if (old <= 8) {
    for (std::size_t t = 0; t < nt; ++t) {
      const u32* v = &p.tri[3 * t];
      for (std::size_t k = 0; k < old; ++k) {
        const u32* w = &old_tri_[3 * k];
        if (v[0] == w[0] && v[1] == w[1] && v[2] == w[2]) {
          p.memo[t] = old_memo_[k];
          break;
        }
      }
    }
    return;
  }
  old_keys_.clear();
  for (std::size_t k = 0; k < old; ++k) {
    if (old_memo_[k].since == kNo) continue;
    old_keys_.push_back({key(&old_tri_[3 * k]), old_tri_[3 * k + 2], u32(k)});
  }
  std::sort(old_keys_.begin(), old_keys_.end(), [](const OldKey& x, const OldKey& y) {
    return x.k != y.k ? x.k < y.k : x.c < y.c;
  });
  for (std::size_t t = 0; t < nt; ++t) {
    const u32* v = &p.tri[3 * t];
    const OldKey q{key(v), v[2], 0};
    auto it = std::lower_bound(old_keys_.begin(), old_keys_.end(), q,
                               [](const OldKey& x, const OldKey& y) {
                                 return x.k != y.k ? x.k < y.k : x.c < y.c;
                               });
    if (it != old_keys_.end() && it->k == q.k && it->c == q.c) p.memo[t] = old_memo_[it->index];
  }
}

/// The facet of each triangle of a patch of several facets: kept from the last triangulation
/// for a triangle that is still there (the same vertices in the same order, so the same
/// centroid and the same answer from locate_facet), looked up for the others.
void Conformer::carry_facets(Patch& p) {
  const std::size_t nt = p.tri.size() / 3, old = old_tri_.size() / 3;
  if (old == 0 || old_tri_facet_.size() != old) {
    assign_facets(p, 0);
    return;
  }
  auto key = [](const u32* v) { return (std::uint64_t(v[0]) << 32) | v[1]; };
  auto less = [](const OldKey& x, const OldKey& y) { return x.k != y.k ? x.k < y.k : x.c < y.c; };
  old_keys_.clear();
  for (std::size_t k = 0; k < old; ++k) {
    old_keys_.push_back({key(&old_tri_[3 * k]), old_tri_[3 * k + 2], u32(k)});
  }
  std::sort(old_keys_.begin(), old_keys_.end(), less);
  for (std::size_t t = 0; t < nt; ++t) {
    const u32* v = &p.tri[3 * t];
    const OldKey q{key(v), v[2], 0};
    auto it = std::lower_bound(old_keys_.begin(), old_keys_.end(), q, less);
    if (it != old_keys_.end() && it->k == q.k && it->c == q.c) {
      p.tri_facet[t] = old_tri_facet_[it->index];
      continue;
    }
    double a[2], b[2], c[2];
    xy_of(p, v[0], a);
    xy_of(p, v[1], b);
    xy_of(p, v[2], c);
    const double centroid[2] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    p.tri_facet[t] = locate_facet(p, centroid);
  }
}

void Conformer::triangulate(u32 pid) {
  Patch& p = patches_[pid];
  // The old triangles and their last tests, for carry_memos().
  // Copies, so each patch keeps its own arrays' memory.
  old_tri_.assign(p.tri.begin(), p.tri.end());
  if (p.facets.size() > 1) old_tri_facet_.assign(p.tri_facet.begin(), p.tri_facet.end());
  if (p.memo.size() == p.tri.size() / 3) {
    old_memo_.assign(p.memo.begin(), p.memo.end());
  } else {
    old_memo_.clear();
  }
  p.memo.clear();
  ++stamp_now_;
  // Scratch buffers are members: most patches are tiny and re-triangulated often.
  std::vector<u32>& g = tri_g_;
  g.clear();
  auto add = [&](u32 v) {
    if (stamp_[v] != stamp_now_) {
      stamp_[v] = stamp_now_;
      local_[v] = u32(g.size());
      g.push_back(v);
    }
  };
  for (u32 v : p.points) add(v);
  for (u32 s : p.segs) {
    add(subs_[s & ~kToggleBit].u);
    add(subs_[s & ~kToggleBit].v);
  }
  // Local order = global order, so the 2D triangulator breaks cocircular ties in the same
  // index order as the kernel's SoS (most of the time with the same result: fewer flips).
  std::sort(g.begin(), g.end());
  for (std::size_t i = 0; i < g.size(); ++i) local_[g[i]] = u32(i);
  std::vector<double>& xy = tri_xy_;
  xy.resize(2 * g.size());
  for (std::size_t i = 0; i < g.size(); ++i) xy_of(p, g[i], &xy[2 * i]);
  if (g.size() == 3 && p.segs.size() == 3 && !p.holes_mode &&
      std::all_of(p.segs.begin(), p.segs.end(), [](u32 s) { return (s & kToggleBit) != 0; })) {
    // A lone triangle: no triangulator needed.
    const Sign o = geom::orient2d(&xy[0], &xy[2], &xy[4]);
    if (o != Sign::Zero) {
      p.tri = {g[0], o == Sign::Positive ? g[1] : g[2], o == Sign::Positive ? g[2] : g[1]};
      p.adj.assign(3, kNo);
      p.tseg.assign(3, kNo);
      for (u32 e = 0; e < 3; ++e) {
        const u32 x = p.tri[(e + 1) % 3], y = p.tri[(e + 2) % 3];
        for (u32 s : p.segs) {
          const Subseg& sub = subs_[s & ~kToggleBit];
          if ((sub.u == x && sub.v == y) || (sub.u == y && sub.v == x)) p.tseg[e] = s & ~kToggleBit;
        }
      }
      p.tri_facet.assign(1, p.facets[0]);
      carry_memos(p);
      p.dirty = false;
      p.checked = false;
      return;
    }
  }
  std::vector<u32>& segs = tri_segs_;
  segs.resize(2 * p.segs.size());
  for (std::size_t i = 0; i < p.segs.size(); ++i) {
    const Subseg& s = subs_[p.segs[i] & ~kToggleBit];
    segs[2 * i] = local_[s.u];
    segs[2 * i + 1] = local_[s.v];
  }
  auto where = [&] {  // built only for a message
    return "conforming_surface: facet " + std::to_string(p.facets[0]) +
           (p.facets.size() > 1
                ? " (patch of " + std::to_string(p.facets.size()) + " coplanar facets)"
                : std::string());
  };
  surface::Cdt2dResult& cdt = tri_cdt_;
  try {
    surface::cdt2d_into(
        xy, segs,
        p.holes_mode && p.holes != kNo
            ? std::span<const double>(hole_xy_.data() + hole_start_[p.holes],
                                      hole_start_[p.holes + 1] - hole_start_[p.holes])
            : std::span<const double>(),
        surface::Cdt2dOptions{}, cdt);
  } catch (const surface::Cdt2dError& e) {
    throw ConformingError(where() + ": triangulation failed: " + e.what());
  }
  for (std::size_t i = 0; i < g.size(); ++i) {
    const u32 r = cdt.representative[i];
    if (r != i) {
      throw ConformingError(where() + ": points " + std::to_string(g[r]) + " " +
                            point_text(&xyz_[3 * std::size_t(g[r])]) + " and " +
                            std::to_string(g[i]) + " " + point_text(&xyz_[3 * std::size_t(g[i])]) +
                            " coincide in the facet's plane");
    }
  }
  const std::size_t nt = cdt.triangles.size() / 3;
  if (cdt.collinear || nt == 0) throw ConformingError(where() + ": nothing to triangulate");
  auto seg_id = [&](u32 s) { return s == kNo ? kNo : (p.segs[s] & ~kToggleBit); };
  auto toggles = [&](u32 s) { return s != kNo && (p.segs[s] & kToggleBit) != 0; };
  std::vector<char>& keep = tri_keep_;
  keep.assign(nt, 1);
  if (!p.holes_mode) {
    std::vector<signed char>& state = tri_state_;
    state.assign(nt, -1);
    std::vector<u32>& stack = tri_stack_;
    stack.clear();
    for (std::size_t t = 0; t < nt; ++t) {
      for (int e = 0; e < 3 && state[t] < 0; ++e) {
        if (cdt.adjacency[3 * t + e] != kNo) continue;
        state[t] = toggles(cdt.edge_segment[3 * t + e]) ? 1 : 0;
        stack.push_back(u32(t));
        while (!stack.empty()) {
          const u32 x = stack.back();
          stack.pop_back();
          for (int k = 0; k < 3; ++k) {
            const u32 a = cdt.adjacency[3 * x + k];
            if (a == kNo || state[a / 3] >= 0) continue;
            state[a / 3] =
                static_cast<signed char>(state[x] ^ (toggles(cdt.edge_segment[3 * x + k]) ? 1 : 0));
            stack.push_back(a / 3);
          }
        }
      }
    }
    for (std::size_t t = 0; t < nt; ++t) keep[t] = state[t] == 1;
  }
  std::vector<u32>& renum = tri_renum_;
  renum.assign(nt, kNo);
  u32 kept = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    if (keep[t]) renum[t] = kept++;
  }
  if (kept == 0) throw ConformingError(where() + ": no part of the facet is left");
  p.tri.resize(3 * std::size_t(kept));
  p.adj.resize(3 * std::size_t(kept));
  p.tseg.resize(3 * std::size_t(kept));
  for (std::size_t t = 0; t < nt; ++t) {
    if (!keep[t]) continue;
    const std::size_t o = 3 * std::size_t(renum[t]);
    for (int e = 0; e < 3; ++e) {
      p.tri[o + e] = g[cdt.triangles[3 * t + e]];
      const u32 a = cdt.adjacency[3 * t + e];
      p.adj[o + e] = a == kNo || renum[a / 3] == kNo ? kNo : 3 * renum[a / 3] + a % 3;
      p.tseg[o + e] = seg_id(cdt.edge_segment[3 * t + e]);
    }
  }
  p.tri_facet.assign(kept, p.facets[0]);
  if (p.facets.size() > 1) carry_facets(p);
  carry_memos(p);
  p.dirty = false;
  p.checked = false;
}

void Conformer::build_locator(const Patch& p, FacetLocator& loc) {
  const std::size_t nt = loc.in_tri.size() / 3;
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  loc.in_xy.resize(6 * nt);
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      double* xy = &loc.in_xy[6 * t + 2 * k];
      xy_of(p, loc.in_tri[3 * t + k], xy);
      lo[0] = std::min(lo[0], xy[0]), lo[1] = std::min(lo[1], xy[1]);
      hi[0] = std::max(hi[0], xy[0]), hi[1] = std::max(hi[1], xy[1]);
    }
  }
  const double w = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const int side = std::max(1, int(std::sqrt(double(nt))));
  const double h = w > 0 ? w / side : 1;
  loc.lo[0] = lo[0], loc.lo[1] = lo[1];
  loc.inv = 1 / h;
  for (int k = 0; k < 2; ++k) {
    loc.dims[k] = std::min(side, int(((k == 0 ? hi[0] : hi[1]) - lo[k]) * loc.inv) + 1);
  }
  auto cell = [&](double x, int k) {
    const int c = int((x - loc.lo[k]) * loc.inv);
    return std::clamp(c, 0, loc.dims[k] - 1);
  };
  // Each triangle goes into the cells of its bounding box that the triangle itself meets (a
  // box would put the long thin triangles of a fan into nearly every cell). The test is
  // conservative: a row is a slab widened by a margin far above rounding, and the triangle's
  // x-range in it is widened by the same margin, so a cell that holds a point of the closed
  // triangle (by the query's own cell function) always lists it.
  const double scale =
      std::max({std::abs(lo[0]), std::abs(lo[1]), std::abs(hi[0]), std::abs(hi[1])});
  const double margin = 0.05 * h + 1e-12 * scale;
  const std::size_t cells = std::size_t(loc.dims[0]) * loc.dims[1];
  loc.start.assign(cells + 1, 0);
  auto row_range = [&](const double* v, int y, int bx0, int bx1, int& x0, int& x1) {
    const double ya = loc.lo[1] + y * h - margin, yb = loc.lo[1] + (y + 1) * h + margin;
    double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
    for (int k = 0; k < 3; ++k) {
      const double* a = v + 2 * k;
      const double* b = v + 2 * ((k + 1) % 3);
      if (a[1] >= ya && a[1] <= yb) xmin = std::min(xmin, a[0]), xmax = std::max(xmax, a[0]);
      if (a[1] == b[1]) continue;
      for (const double yl : {ya, yb}) {
        if (yl < std::min(a[1], b[1]) || yl > std::max(a[1], b[1])) continue;
        const double x = a[0] + (yl - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
        xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      }
    }
    if (!(xmin <= xmax)) {
      x0 = bx0, x1 = bx1;  // nothing found (cannot happen for a row of the box): the box row
      return;
    }
    x0 = std::max(bx0, cell(xmin - margin, 0));
    x1 = std::min(bx1, cell(xmax + margin, 0));
  };
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<u32> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < cells; ++c) loc.start[c + 1] += loc.start[c];
      loc.ids.resize(loc.start[cells]);
      fill.assign(loc.start.begin(), loc.start.end() - 1);
    }
    for (std::size_t t = 0; t < nt; ++t) {
      const double* v = &loc.in_xy[6 * t];
      const int bx0 = cell(std::min({v[0], v[2], v[4]}), 0);
      const int bx1 = cell(std::max({v[0], v[2], v[4]}), 0);
      const int by0 = cell(std::min({v[1], v[3], v[5]}), 1);
      const int by1 = cell(std::max({v[1], v[3], v[5]}), 1);
      for (int y = by0; y <= by1; ++y) {
        int x0 = bx0, x1 = bx1;
        if (by0 != by1 && bx0 != bx1) row_range(v, y, bx0, bx1, x0, x1);
        for (int x = x0; x <= x1; ++x) {
          const std::size_t c = std::size_t(y) * loc.dims[0] + x;
          if (pass == 0) {
            ++loc.start[c + 1];
          } else {
            loc.ids[fill[c]++] = u32(t);
          }
        }
      }
    }
  }
}

u32 Conformer::locate_facet(const Patch& p, const double* q) const {
  if (p.locator == kNo) return p.facets[0];
  const FacetLocator& loc = locators_[p.locator];
  // The input triangle containing q (closed; the first in input order), from the cell of q in
  // the patch's grid, which lists every input triangle meeting it. When none contains q (a
  // centroid in a crack of rounding), the last input triangle whose box holds q.
  const int cx = std::clamp(int((q[0] - loc.lo[0]) * loc.inv), 0, loc.dims[0] - 1);
  const int cy = std::clamp(int((q[1] - loc.lo[1]) * loc.inv), 0, loc.dims[1] - 1);
  const std::size_t cell = std::size_t(cy) * loc.dims[0] + cx;
  auto in_box = [&](const double* v) {
    return !(q[0] < std::min({v[0], v[2], v[4]}) || q[0] > std::max({v[0], v[2], v[4]}) ||
             q[1] < std::min({v[1], v[3], v[5]}) || q[1] > std::max({v[1], v[3], v[5]}));
  };
  for (u32 k = loc.start[cell]; k < loc.start[cell + 1]; ++k) {
    const u32 t = loc.ids[k];
    const double* v = &loc.in_xy[6 * std::size_t(t)];
    if (!in_box(v)) continue;
    const Sign s0 = geom::orient2d(v, v + 2, q), s1 = geom::orient2d(v + 2, v + 4, q),
               s2 = geom::orient2d(v + 4, v, q);
    const bool neg = s0 == Sign::Negative || s1 == Sign::Negative || s2 == Sign::Negative;
    const bool pos = s0 == Sign::Positive || s1 == Sign::Positive || s2 == Sign::Positive;
    if (!(neg && pos)) return loc.in_tri_facet[t];
  }
  for (std::size_t t = loc.in_tri_facet.size(); t-- > 0;) {
    if (in_box(&loc.in_xy[6 * t])) return loc.in_tri_facet[t];
  }
  return p.facets[0];
}

void Conformer::assign_facets(Patch& p, std::size_t first_tri) {
  for (std::size_t t = first_tri; 3 * t < p.tri.size(); ++t) {
    double a[2], b[2], c[2];
    xy_of(p, p.tri[3 * t], a);
    xy_of(p, p.tri[3 * t + 1], b);
    xy_of(p, p.tri[3 * t + 2], c);
    const double q[2] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    p.tri_facet[t] = locate_facet(p, q);
  }
}

void Conformer::triangulate_dirty() {
  const auto t0 = Clock::now();
  std::size_t done = 0;
  for (u32 pid = 0; pid < patches_.size(); ++pid) {
    if (!patches_[pid].dirty) continue;
    triangulate(pid);
    if (opt_.progress && (++done % 4096) == 0) opt_.progress("triangulate", done, 0);
  }
  out_.stats.triangulate_seconds += seconds_since(t0);
}

// --- points and splits ------------------------------------------------------------------------

u32 Conformer::add_point(const double* p, SurfacePointKind kind) {
  const u32 id = u32(xyz_.size() / 3);
  xyz_.insert(xyz_.end(), p, p + 3);
  out_.point_kind.push_back(kind);
  stamp_.push_back(0);
  local_.push_back(0);
  ++steiner_;
  return id;
}

void Conformer::check_limit() {
  if (steiner_limit_ == 0) {
    // Automatic: generous for real inputs (they need a fraction of their size), yet reached in
    // seconds where splitting cannot end (surfaces closer than rounding, folds at tiny angles).
    steiner_limit_ = opt_.max_steiner_points != 0
                         ? opt_.max_steiner_points
                         : std::max<std::size_t>(20000, 20 * (plc_.num_points() + plc_.num_facets()));
  }
  if (steiner_ > steiner_limit_) {
    throw ConformingError("conforming_surface: more than " + std::to_string(steiner_limit_) +
                          " Steiner points; " + concentration() +
                          "; splitting that does not end means surfaces that nearly touch or "
                          "meet at a tiny angle there");
  }
}

std::string Conformer::concentration() const {
  std::string s;
  std::size_t best = 0;
  u32 where = kNo;
  for (u32 pid = 0; pid < patches_.size(); ++pid) {
    if (patches_[pid].steiner > best) best = patches_[pid].steiner, where = pid;
  }
  if (where != kNo) {
    s += "most facet points (" + std::to_string(best) + ") in facet " +
         std::to_string(patches_[where].facets[0]) + " near " +
         point_text(&xyz_[3 * std::size_t(patches_[where].facets.empty()
                                              ? 0
                                              : plc_.polygon(plc_.facet_first_polygon(
                                                    patches_[where].facets[0]))[0])]);
  }
  best = 0;
  where = kNo;
  for (u32 e = 0; e < edge_splits_.size(); ++e) {
    if (edge_splits_[e] > best) best = edge_splits_[e], where = e;
  }
  if (where != kNo) {
    if (!s.empty()) s += "; ";
    s += "most segment splits (" + std::to_string(best) + ") on the edge " +
         std::to_string(edge_ends_[2 * where]) + "-" + std::to_string(edge_ends_[2 * where + 1]) +
         " from " + point_text(&xyz_[3 * std::size_t(edge_ends_[2 * where])]) + " to " +
         point_text(&xyz_[3 * std::size_t(edge_ends_[2 * where + 1])]);
  }
  return s;
}

void Conformer::split_subseg(u32 s) {
  const u32 u = subs_[s].u, v = subs_[s].v;
  const double* pu = &xyz_[3 * std::size_t(u)];
  const double* pv = &xyz_[3 * std::size_t(v)];
  const bool iu = out_.point_kind[u] == SurfacePointKind::Input;
  const bool iv = out_.point_kind[v] == SurfacePointKind::Input;
  geom::Vec3 m;
  if (iu == iv) {
    m = geom::midpoint(pu, pv);
  } else {
    // Concentric shells (Ruppert 1995; Shewchuk 2002): split at a power-of-two distance from
    // the input vertex, the one nearest to half the length, so that subsegments near a vertex
    // where several feature edges meet at a small angle end at equal distances from it.
    const double* o = iu ? pu : pv;
    const double* w = iu ? pv : pu;
    const double len = geom::distance(o, w);
    const double d = std::ldexp(1.0, int(std::lround(std::log2(0.5 * len))));
    const double f = d / len;
    m = {o[0] + (w[0] - o[0]) * f, o[1] + (w[1] - o[1]) * f, o[2] + (w[2] - o[2]) * f};
  }
  for (int k = 0; k < 3; ++k) {
    if (std::abs(m[k]) < geom::kMinNonzeroCoordinate) m[k] = 0;
  }
  if ((m[0] == pu[0] && m[1] == pu[1] && m[2] == pu[2]) ||
      (m[0] == pv[0] && m[1] == pv[1] && m[2] == pv[2])) {
    throw ConformingError("conforming_surface: the subsegment " + point_text(pu) + " - " +
                          point_text(pv) + " is too short to split; " + concentration());
  }
  const u32 id = add_point(m.data(), SurfacePointKind::Segment);
  const u32 e = subs_[s].edge;
  ++edge_splits_[e];
  // deviation from the feature edge's line
  {
    const double* a = &xyz_[3 * std::size_t(edge_ends_[2 * e])];
    const double* b = &xyz_[3 * std::size_t(edge_ends_[2 * e + 1])];
    const geom::Vec3 ab = geom::sub(b, a), am = geom::sub(m.data(), a);
    const double dev = geom::norm(geom::cross(ab, am)) / geom::norm(ab);
    out_.stats.max_deviation = std::max(out_.stats.max_deviation, dev);
  }
  const u32 s2 = u32(subs_.size());
  subs_[s].v = id;
  subs_.push_back({id, v, e});
  for (u32 k = edge_patch_start_[e]; k < edge_patch_start_[e + 1]; ++k) {
    Patch& p = patches_[edge_patch_[k] & ~kToggleBit];
    p.segs.push_back(s2 | (edge_patch_[k] & kToggleBit));
    p.dirty = true;
  }
  ++out_.stats.segment_splits;
}

void Conformer::apply_splits(std::vector<u32>& subsegs) {
  std::sort(subsegs.begin(), subsegs.end());
  subsegs.erase(std::unique(subsegs.begin(), subsegs.end()), subsegs.end());
  for (u32 s : subsegs) split_subseg(s);
  subsegs.clear();
  check_limit();
}

// --- local pass -------------------------------------------------------------------------------

void Conformer::rebuild_grids() {
  if (grid_points_ != xyz_.size()) {
    grid_.build(xyz_, lo_, hi_);
    grid_points_ = xyz_.size();
  }
  seg_mid_.resize(3 * subs_.size());
  max_seg_radius_ = 0;
  for (std::size_t s = 0; s < subs_.size(); ++s) {
    const double* a = &xyz_[3 * std::size_t(subs_[s].u)];
    const double* b = &xyz_[3 * std::size_t(subs_[s].v)];
    const geom::Vec3 m = geom::midpoint(a, b);
    std::copy(m.begin(), m.end(), &seg_mid_[3 * s]);
    max_seg_radius_ = std::max(max_seg_radius_, 0.5 * geom::distance(a, b));
  }
  seg_grid_.build(seg_mid_, lo_, hi_);
}

bool Conformer::subseg_encroached(u32 s) const {
  const u32 u = subs_[s].u, v = subs_[s].v;
  const double* a = &xyz_[3 * std::size_t(u)];
  const double* b = &xyz_[3 * std::size_t(v)];
  const geom::Vec3 m = geom::midpoint(a, b);
  const double l2 = geom::norm2(geom::sub(a, b));
  const double r = 0.5 * std::sqrt(l2);
  bool hit = false;
  grid_.visit(m.data(), r, [&](u32 i) {
    if (i == u || i == v) return true;
    const double* p = &xyz_[3 * std::size_t(i)];
    if (geom::dot(geom::sub(a, p), geom::sub(b, p)) < -1e-12 * l2) {
      hit = true;
      return false;
    }
    return true;
  });
  return hit;
}

/// Some sphere through a, b, c with centre within R of the circumcentre along the normal is
/// empty (floating point): the triangle is almost surely a Delaunay face. Centres c + t n;
/// a point p is outside sphere(t) iff 2 t (n·(p-c)) <= |p-c|^2 - R^2, a half-line in t.
Local Conformer::triangle_safe(u32 a, u32 b, u32 c, SafeMemo& memo) const {
  const double* pa = &xyz_[3 * std::size_t(a)];
  const double* pb = &xyz_[3 * std::size_t(b)];
  const double* pc = &xyz_[3 * std::size_t(c)];
  geom::Vec3& cc = memo.cc;
  double& r = memo.r;
  cc = geom::triangle_circumcenter(pa, pb, pc);
  const double r2 = geom::norm2(geom::sub(pa, cc.data()));
  r = std::sqrt(r2);
  memo.stage = 3;
  if (!std::isfinite(r2)) return Local::Unknown;
  geom::Vec3 n = geom::cross(geom::sub(pb, pa), geom::sub(pc, pa));
  n = geom::scale(n, 1 / geom::norm(n));
  const double tol = 1e-10 * r2;
  bool empty_ball = true;
  grid_.visit(cc.data(), r, [&](u32 i) {
    if (i == a || i == b || i == c) return true;
    const geom::Vec3 d = geom::sub(&xyz_[3 * std::size_t(i)], cc.data());
    if (geom::norm2(d) < r2 - tol) {
      empty_ball = false;
      return false;
    }
    return true;
  });
  memo.stage = 0;
  if (empty_ball) return Local::Safe;
  // Centres within k R of the circumcentre: the spheres lie in the ball of radius
  // (k + sqrt(1 + k^2)) R around it. Small k first (cheap), then a wider search for near-flat
  // folds, whose empty spheres are large. The constraints of the points seen bound the
  // interval over all t: when that is already empty, no sphere can be empty (Unsafe); when it
  // is not but misses [-kR, kR], only the exact tetrahedralization can tell (Unknown).
  const double eps = 1e-9 * r;
  double tmin = -std::numeric_limits<double>::infinity();
  double tmax = std::numeric_limits<double>::infinity();
  // One point's constraint on the interval; false once the interval is empty.
  auto bound = [&](u32 i) {
    if (i == a || i == b || i == c) return true;
    const geom::Vec3 d = geom::sub(&xyz_[3 * std::size_t(i)], cc.data());
    const double q = geom::norm2(d) - r2;
    const double h = geom::dot(n, d);
    if (std::abs(h) <= 1e-12 * r) {
      if (q < -tol) tmin = std::numeric_limits<double>::infinity();
    } else if (h > 0) {
      tmax = std::min(tmax, q / (2 * h));
    } else {
      tmin = std::max(tmin, q / (2 * h));
    }
    return tmax - tmin > eps;
  };
  grid_.visit(cc.data(), (1 + std::sqrt(2.0)) * r * 1.001, bound);
  memo.stage = 1;
  if (!(tmax - tmin > eps)) return Local::Unsafe;
  if (std::min(tmax, r) - std::max(tmin, -r) > eps) return Local::Safe;
  // The wide search, k = 8: the points within (k + sqrt(1 + k^2)) R (1.001) of the circumcentre
  // further bound the interval. It lies on one side, t > R (or t < -R), and only its far end
  // can move: a point that raises the near end lies below the plane (above, for t < -R) and
  // inside the circumsphere, and was seen. When the near end is within [-kR, kR], only whether
  // the far end comes within eps of it decides (Safe or Unsafe), and a point moves it that far
  // only when it lies inside the sphere centred at the near end (plus eps), which lies inside
  // the wide ball; so the search is that sphere (widened by 1e-3 relative, far above rounding).
  // Otherwise only Unsafe or Unknown remain, decided by the same sphere among the points of
  // the wide ball's cells.
  const double k = kWideSearch;
  const double wide = (k + std::sqrt(1 + k * k)) * r * 1.001;
  const bool up = tmin > 0;  // else tmax < 0: the interval is not empty and misses [-R, R]
  const double s = (std::abs(up ? tmin : tmax) + eps) * 1.001 + 1e-6 * r;
  const double sr = std::sqrt(r2 + s * s) * 1.001;
  const double sign = up ? 1 : -1;
  memo.stage = 2;
  memo.s = sign * s;
  double wide_lo[3], wide_hi[3], sphere_lo[3], sphere_hi[3];
  for (int m = 0; m < 3; ++m) {
    const double centre = cc[m] + sign * s * n[m];
    sphere_lo[m] = centre - sr, sphere_hi[m] = centre + sr;
    wide_lo[m] = cc[m] - wide, wide_hi[m] = cc[m] + wide;
  }
  if (up ? tmin < k * r : tmax > -k * r) {
    double lo[3], hi[3];
    for (int m = 0; m < 3; ++m) {
      lo[m] = std::max(sphere_lo[m], wide_lo[m]);
      hi[m] = std::min(sphere_hi[m], wide_hi[m]);
    }
    grid_.visit_box(lo, hi, bound);
  } else {
    grid_.visit_cells_of_both(wide_lo, wide_hi, sphere_lo, sphere_hi, bound);
  }
  if (!(tmax - tmin > eps)) return Local::Unsafe;
  if (std::min(tmax, k * r) - std::max(tmin, -k * r) > eps) return Local::Safe;
  return Local::Unknown;
}

/// A triangle found Safe at the previous test is still Safe when none of the points added since
/// lies in the region its verdict depended on: the circumball (empty-ball stage), the k = 1 ball
/// (k = 1 stage), or that ball and the sphere at the near end (wide stage); the proofs are in
/// triangle_safe's comments (points elsewhere cannot cut the part of the interval that made the
/// verdict). The points added since are those of the local pass's grid of new points.
bool Conformer::memo_still_safe(const u32* v, const SafeMemo& m) const {
  const double* cc = m.cc.data();
  double lo[3], hi[3];
  const double reach = m.stage == 0 ? m.r : (1 + std::sqrt(2.0)) * m.r * 1.001;
  for (int k = 0; k < 3; ++k) lo[k] = cc[k] - reach, hi[k] = cc[k] + reach;
  if (m.stage == 2) {
    const double* pa = &xyz_[3 * std::size_t(v[0])];
    geom::Vec3 n = geom::cross(geom::sub(&xyz_[3 * std::size_t(v[1])], pa),
                               geom::sub(&xyz_[3 * std::size_t(v[2])], pa));
    n = geom::scale(n, 1 / geom::norm(n));
    const double sr = std::sqrt(m.r * m.r + m.s * m.s) * 1.001;
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], cc[k] + m.s * n[k] - sr);
      hi[k] = std::max(hi[k], cc[k] + m.s * n[k] + sr);
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!(lo[k] <= new_hi_[k] && hi[k] >= new_lo_[k])) return true;  // misses the new points
  }
  bool hit = false;
  visit_new_points(lo, hi, [&](const double* x) {
    hit = x[0] >= lo[0] && x[0] <= hi[0] && x[1] >= lo[1] && x[1] <= hi[1] && x[2] >= lo[2] &&
          x[2] <= hi[2];
    return !hit;
  });
  return !hit;
}

/// Walks from triangle t of patch p towards `target` (2D); returns the triangle containing it,
/// or kNo with `crossed` = the subsegment met on the way (or kNo when the walk gave up).
u32 Conformer::walk(const Patch& p, u32 t, const double* target, u32& crossed) const {
  crossed = kNo;
  double c0[2];
  {
    double a[2], b[2], c[2];
    xy_of(p, p.tri[3 * t], a);
    xy_of(p, p.tri[3 * t + 1], b);
    xy_of(p, p.tri[3 * t + 2], c);
    c0[0] = (a[0] + b[0] + c[0]) / 3;
    c0[1] = (a[1] + b[1] + c[1]) / 3;
  }
  const std::size_t limit = p.tri.size() + 16;
  for (std::size_t step = 0; step < limit; ++step) {
    double v[3][2];
    for (int k = 0; k < 3; ++k) xy_of(p, p.tri[3 * t + k], v[k]);
    int exit = -1, fallback = -1;
    for (int e = 0; e < 3; ++e) {
      const double* a = v[(e + 1) % 3];
      const double* b = v[(e + 2) % 3];
      if (geom::orient2d(a, b, target) != Sign::Negative) continue;
      fallback = e;
      const Sign sa = geom::orient2d(c0, target, a), sb = geom::orient2d(c0, target, b);
      if (sa != sb || sa == Sign::Zero) {
        exit = e;
        break;
      }
    }
    if (exit < 0) exit = fallback;
    if (exit < 0) return t;
    if (p.tseg[3 * t + exit] != kNo || p.adj[3 * t + exit] == kNo) {
      crossed = p.tseg[3 * t + exit];
      return kNo;
    }
    t = p.adj[3 * t + exit] / 3;
  }
  return kNo;
}

bool Conformer::adopt_extra_point(u32 pid, u32 t) {
  // An extra point exactly in the triangle's plane and strictly inside it can only be a vertex
  // of the surface: it joins the patch (no circumcentre would ever remove it).
  Patch& p = patches_[pid];
  const u32* v = &p.tri[3 * t];
  const double* a = &xyz_[3 * std::size_t(v[0])];
  const double* b = &xyz_[3 * std::size_t(v[1])];
  const double* c = &xyz_[3 * std::size_t(v[2])];
  const geom::Vec3 cc = geom::triangle_circumcenter(a, b, c);
  const double r = geom::distance(a, cc.data());
  if (!std::isfinite(r)) return false;
  const std::size_t e0 = out_.num_input_points, e1 = e0 + out_.num_extra_points;
  u32 found = kNo;
  grid_.visit(cc.data(), r, [&](u32 i) {
    if (i < e0 || i >= e1 || adopted_[i - e0]) return true;
    const double* q = &xyz_[3 * std::size_t(i)];
    if (geom::orient3d(a, b, c, q) != Sign::Zero) return true;
    double xa[2], xb[2], xc[2], xq[2];
    xy_of(p, v[0], xa);
    xy_of(p, v[1], xb);
    xy_of(p, v[2], xc);
    xy_of(p, i, xq);
    if (geom::orient2d(xa, xb, xq) == Sign::Positive &&
        geom::orient2d(xb, xc, xq) == Sign::Positive &&
        geom::orient2d(xc, xa, xq) == Sign::Positive) {
      found = i;
      return false;
    }
    return true;
  });
  if (found == kNo) return false;
  adopted_[found - e0] = 1;
  p.points.push_back(found);
  p.dirty = true;
  return true;
}

void Conformer::insert_facet_points(const std::vector<std::pair<u32, u32>>& candidates,
                                    std::vector<u32>& splits) {
  // Per candidate patch, its triangles' marks: a slice of one array (scratch kept between
  // calls; fresh memory is expensive).
  std::vector<u32>& first = used_first_;
  first.resize(patches_.size(), kNo);
  used_.clear();
  for (auto [pid, t] : candidates) {
    if (first[pid] != kNo) continue;
    first[pid] = u32(used_.size());
    used_.resize(used_.size() + patches_[pid].tri.size() / 3, 0);
  }
  std::vector<u32>& stack = used_stack_;
  for (auto [pid, t] : candidates) {
    Patch& p = patches_[pid];
    char* u = used_.data() + first[pid];
    if (u[t]) continue;
    if (out_.num_extra_points > 0 && adopt_extra_point(pid, t)) {
      u[t] = 1;
      continue;
    }
    const double* a = &xyz_[3 * std::size_t(p.tri[3 * t])];
    const double* b = &xyz_[3 * std::size_t(p.tri[3 * t + 1])];
    const double* c = &xyz_[3 * std::size_t(p.tri[3 * t + 2])];
    geom::Vec3 cc = geom::triangle_circumcenter(a, b, c);
    if (!std::isfinite(cc[0]) || !std::isfinite(cc[1]) || !std::isfinite(cc[2])) continue;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(cc[k]) < geom::kMinNonzeroCoordinate) cc[k] = 0;
    }
    double q[2];
    p.proj.apply(frames_, cc.data(), q);
    u32 crossed = kNo;
    const u32 s = walk(p, t, q, crossed);
    if (s == kNo) {
      if (crossed != kNo) splits.push_back(crossed);
      continue;
    }
    // On a constraint edge of the containing triangle: that subsegment is encroached.
    bool on_seg = false;
    for (int e = 0; e < 3; ++e) {
      if (p.tseg[3 * s + e] == kNo) continue;
      double x[2], y[2];
      xy_of(p, p.tri[3 * s + (e + 1) % 3], x);
      xy_of(p, p.tri[3 * s + (e + 2) % 3], y);
      if (geom::orient2d(x, y, q) == Sign::Zero) {
        splits.push_back(p.tseg[3 * s + e]);
        on_seg = true;
      }
    }
    if (on_seg) continue;
    // Encroachment redirect: the point must not lie in the diametral ball of any subsegment.
    bool enc = false;
    seg_grid_.visit(cc.data(), max_seg_radius_, [&](u32 k) {
      const double* x = &xyz_[3 * std::size_t(subs_[k].u)];
      const double* y = &xyz_[3 * std::size_t(subs_[k].v)];
      const double l2 = geom::norm2(geom::sub(x, y));
      if (geom::dot(geom::sub(x, cc.data()), geom::sub(y, cc.data())) < -1e-12 * l2) {
        splits.push_back(k);
        enc = true;
      }
      return true;
    });
    if (enc) continue;
    bool dup = false;
    grid_.visit(cc.data(), 0, [&](u32 i) {
      const double* x = &xyz_[3 * std::size_t(i)];
      if (x[0] == cc[0] && x[1] == cc[1] && x[2] == cc[2]) dup = true;
      return !dup;
    });
    if (dup) continue;
    const u32 id = add_point(cc.data(), SurfacePointKind::Facet);
    p.points.push_back(id);
    p.dirty = true;
    ++p.steiner;
    ++out_.stats.facet_splits;
    {
      const u32 f = p.tri_facet[t];
      const auto& tr = facet_triples_[f];
      if (facet_has_triple_[f]) {
        const double* o = &xyz_[3 * std::size_t(tr[0])];
        const geom::Vec3 n = geom::cross(geom::sub(&xyz_[3 * std::size_t(tr[1])], o),
                                         geom::sub(&xyz_[3 * std::size_t(tr[2])], o));
        const double dev = std::abs(geom::dot(n, geom::sub(cc.data(), o))) / geom::norm(n);
        out_.stats.max_deviation = std::max(out_.stats.max_deviation, dev);
      }
    }
    // Mark the 2D cavity of the new point, so no other point of this batch lands in it.
    u[t] = 1;
    u[s] = 1;
    stack.assign(1, s);
    while (!stack.empty()) {
      const u32 x = stack.back();
      stack.pop_back();
      for (int e = 0; e < 3; ++e) {
        const u32 nb = p.adj[3 * x + e];
        if (nb == kNo || p.tseg[3 * x + e] != kNo || u[nb / 3]) continue;
        const u32 y = nb / 3;
        double v0[2], v1[2], v2[2];
        xy_of(p, p.tri[3 * y], v0);
        xy_of(p, p.tri[3 * y + 1], v1);
        xy_of(p, p.tri[3 * y + 2], v2);
        if (geom::incircle(v0, v1, v2, q) == Sign::Positive) {
          u[y] = 1;
          stack.push_back(y);
        }
      }
    }
  }
  for (auto [pid, t] : candidates) first[pid] = kNo;
}

void Conformer::local_pass() {
  std::vector<u32> splits;
  std::vector<std::pair<u32, u32>> candidates;
  for (std::size_t iter = 0; iter < 10000; ++iter) {
    ++iterations_;
    if (opt_.progress) opt_.progress("conform", iterations_, steiner_);
    triangulate_dirty();
    rebuild_grids();
    // Subsegments on the surface need no test of their own: a triangle that is a Delaunay
    // face brings its edges. Free segments must be Gabriel edges.
    for (u32 s = 0; s < subs_.size(); ++s) {
      if (edge_gabriel_[subs_[s].edge] && subseg_encroached(s)) splits.push_back(s);
    }
    if (!splits.empty()) {
      apply_splits(splits);
      continue;
    }
    candidates.clear();
    // Only patches changed, or with a new point within the reach of their tests, are tested
    // again (after a few new points only: the reach box does not hold the wide searches'
    // spheres, so a patch skipped after many new points could miss a change they would see).
    const std::size_t np = xyz_.size() / 3;
    for (int k = 0; k < 3; ++k) {
      new_lo_[k] = std::numeric_limits<double>::infinity();
      new_hi_[k] = -std::numeric_limits<double>::infinity();
    }
    for (std::size_t i = checked_points_; i < np; ++i) {
      for (int k = 0; k < 3; ++k) {
        new_lo_[k] = std::min(new_lo_[k], xyz_[3 * i + k]);
        new_hi_[k] = std::max(new_hi_[k], xyz_[3 * i + k]);
      }
    }
    // The new points in a uniform grid over their box, so that a patch looks only at the
    // cells its reach box meets (patches x new points would dominate on large inputs).
    new_xyz_.assign(xyz_.begin() + 3 * std::ptrdiff_t(checked_points_), xyz_.end());
    if (np > checked_points_) new_grid_.build(new_xyz_, new_lo_, new_hi_);
    for (u32 pid = 0; pid < patches_.size(); ++pid) {
      Patch& p = patches_[pid];
      if (p.checked && np - checked_points_ <= kFewNewPoints) {
        bool overlap = true;
        for (int k = 0; k < 3; ++k) {
          overlap = overlap && new_lo_[k] <= p.reach_hi[k] && new_hi_[k] >= p.reach_lo[k];
        }
        if (!overlap) continue;
        bool near = false;
        visit_new_points(p.reach_lo.data(), p.reach_hi.data(), [&](const double* x) {
          near = x[0] >= p.reach_lo[0] && x[0] <= p.reach_hi[0] && x[1] >= p.reach_lo[1] &&
                 x[1] <= p.reach_hi[1] && x[2] >= p.reach_lo[2] && x[2] <= p.reach_hi[2];
          return !near;
        });
        if (!near) continue;
      }
      const std::size_t before = candidates.size();
      std::size_t unknown = 0;
      for (int k = 0; k < 3; ++k) {
        p.reach_lo[k] = std::numeric_limits<double>::infinity();
        p.reach_hi[k] = -std::numeric_limits<double>::infinity();
      }
      // Triangles found Safe at the previous test (the same triangle, kept by a
      // re-triangulation or not; no new point where their verdict was decided) are Safe again
      // without a search, however many points were added.
      const std::size_t nt = p.tri.size() / 3;
      if (p.memo.size() != nt) p.memo.assign(nt, SafeMemo{});
      for (u32 t = 0; t < nt; ++t) {
        const u32* v = &p.tri[3 * t];
        SafeMemo& memo = p.memo[t];
        Local verdict = Local::Safe;
        if (!(memo.since == checked_points_ && memo_still_safe(v, memo))) {
          verdict = triangle_safe(v[0], v[1], v[2], memo);
        }
        memo.since = verdict == Local::Safe ? u32(np) : kNo;
        if (verdict == Local::Unsafe) candidates.push_back({pid, t});
        unknown += verdict == Local::Unknown;
        const double r = 2.5 * memo.r;
        for (int k = 0; k < 3; ++k) {
          p.reach_lo[k] = std::min(p.reach_lo[k], memo.cc[k] - r);
          p.reach_hi[k] = std::max(p.reach_hi[k], memo.cc[k] + r);
        }
      }
      p.checked = candidates.size() == before && unknown == 0 &&
                  std::isfinite(p.reach_lo[0] + p.reach_lo[1] + p.reach_lo[2] + p.reach_hi[0] +
                                p.reach_hi[1] + p.reach_hi[2]);
    }
    checked_points_ = np;
    if (candidates.empty()) return;
    const std::size_t before = steiner_;
    insert_facet_points(candidates, splits);
    apply_splits(splits);
    if (steiner_ == before) return;  // nothing the local pass can do; the exact rounds decide
  }
}

// --- exact rounds -----------------------------------------------------------------------------

void Conformer::build_vertex_tets(const TetMesh& m) {
  dt_ = &m;
  const std::size_t nv = xyz_.size() / 3;
  vt_start_.assign(nv + 1, 0);
  const std::size_t slots = m.num_tet_slots();
  for (std::size_t t = 0; t < slots; ++t) {
    if (m.is_deleted(TetId(t)) || m.is_ghost(TetId(t))) continue;
    for (int i = 0; i < 4; ++i) ++vt_start_[m.tet_vertices[4 * t + i] + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) vt_start_[v + 1] += vt_start_[v];
  vt_tets_.resize(vt_start_[nv]);
  std::vector<u32> fill(vt_start_.begin(), vt_start_.end() - 1);
  for (std::size_t t = 0; t < slots; ++t) {
    if (m.is_deleted(TetId(t)) || m.is_ghost(TetId(t))) continue;
    for (int i = 0; i < 4; ++i) vt_tets_[fill[m.tet_vertices[4 * t + i]]++] = u32(t);
  }
}

bool Conformer::is_edge(u32 a, u32 b) const {
  if (vt_start_[a + 1] - vt_start_[a] > vt_start_[b + 1] - vt_start_[b]) std::swap(a, b);
  for (u32 k = vt_start_[a]; k < vt_start_[a + 1]; ++k) {
    const VertexId* v = &dt_->tet_vertices[4 * std::size_t(vt_tets_[k])];
    if (v[0] == b || v[1] == b || v[2] == b || v[3] == b) return true;
  }
  return false;
}

bool Conformer::is_face(u32 a, u32 b, u32 c) const {
  for (u32 k = vt_start_[a]; k < vt_start_[a + 1]; ++k) {
    const VertexId* v = &dt_->tet_vertices[4 * std::size_t(vt_tets_[k])];
    const bool hb = v[0] == b || v[1] == b || v[2] == b || v[3] == b;
    const bool hc = v[0] == c || v[1] == c || v[2] == c || v[3] == c;
    if (hb && hc) return true;
  }
  return false;
}

/// The face 4t+f holding {a, b, c} in the first tet of a's list that has b and c (the lists
/// are in tet order: the real tet of smaller id), or kNo.
u32 Conformer::face_of(u32 a, u32 b, u32 c) const {
  for (u32 k = vt_start_[a]; k < vt_start_[a + 1]; ++k) {
    const u32 t = vt_tets_[k];
    const VertexId* v = &dt_->tet_vertices[4 * std::size_t(t)];
    const bool hb = v[0] == b || v[1] == b || v[2] == b || v[3] == b;
    const bool hc = v[0] == c || v[1] == c || v[2] == c || v[3] == c;
    if (!(hb && hc)) continue;
    for (u32 f = 0; f < 4; ++f) {
      if (v[f] != a && v[f] != b && v[f] != c) return 4 * t + f;
    }
  }
  return kNo;
}

bool Conformer::try_flip(u32 pid, u32 t, u32 e) {
  Patch& p = patches_[pid];
  const u32 ad = p.adj[3 * t + e];
  if (ad == kNo || p.tseg[3 * t + e] != kNo) return false;
  const u32 t2 = ad / 3, e2 = ad % 3;
  const u32 c = p.tri[3 * t + e], a = p.tri[3 * t + (e + 1) % 3], b = p.tri[3 * t + (e + 2) % 3];
  const u32 d = p.tri[3 * t2 + e2];
  double xa[2], xb[2], xc[2], xd[2];
  xy_of(p, a, xa);
  xy_of(p, b, xb);
  xy_of(p, c, xc);
  xy_of(p, d, xd);
  if (geom::orient2d(xa, xd, xc) != Sign::Positive ||
      geom::orient2d(xd, xb, xc) != Sign::Positive) {
    return false;
  }
  if (!is_face(a, d, c) || !is_face(d, b, c)) return false;
  const u32 n1 = p.adj[3 * t + (e + 1) % 3], s1 = p.tseg[3 * t + (e + 1) % 3];      // (b,c)
  const u32 n2 = p.adj[3 * t + (e + 2) % 3], s2 = p.tseg[3 * t + (e + 2) % 3];      // (c,a)
  const u32 n3 = p.adj[3 * t2 + (e2 + 1) % 3], s3 = p.tseg[3 * t2 + (e2 + 1) % 3];  // (a,d)
  const u32 n4 = p.adj[3 * t2 + (e2 + 2) % 3], s4 = p.tseg[3 * t2 + (e2 + 2) % 3];  // (d,b)
  auto set = [&](u32 x, int k, u32 v, u32 nb, u32 sg) {
    p.tri[3 * x + k] = v;
    p.adj[3 * x + k] = nb;
    p.tseg[3 * x + k] = sg;
    if (nb != kNo && nb != 3 * t && nb != 3 * t2 + 1) p.adj[nb] = 3 * x + u32(k);
  };
  // t = (a, d, c), t2 = (d, b, c)
  set(t, 0, a, 3 * t2 + 1, kNo);
  set(t, 1, d, n2, s2);
  set(t, 2, c, n3, s3);
  set(t2, 0, d, n1, s1);
  set(t2, 1, b, 3 * t + 0, kNo);
  set(t2, 2, c, n4, s4);
  if (p.facets.size() > 1) {
    for (u32 x : {t, t2}) {
      double q0[2], q1[2], q2[2];
      xy_of(p, p.tri[3 * x], q0);
      xy_of(p, p.tri[3 * x + 1], q1);
      xy_of(p, p.tri[3 * x + 2], q2);
      const double q[2] = {(q0[0] + q1[0] + q2[0]) / 3, (q0[1] + q1[1] + q2[1]) / 3};
      p.tri_facet[x] = locate_facet(p, q);
    }
  }
  if (!p.memo.empty()) p.memo[t].since = p.memo[t2].since = kNo;
  ++out_.stats.flips;
  return true;
}

void Conformer::exact_rounds() {
  std::vector<u32> splits;
  std::vector<std::pair<u32, u32>> candidates;
  const std::size_t max_rounds = 64;
  for (std::size_t round = 0;; ++round) {
    if (round >= max_rounds) {
      throw ConformingError("conforming_surface: no conforming surface after " +
                            std::to_string(max_rounds) + " Delaunay rounds; " + concentration());
    }
    triangulate_dirty();
    const auto t0 = Clock::now();
    try {
      out_.delaunay = delaunay(xyz_);
    } catch (const std::exception& e) {
      throw ConformingError(
          std::string("conforming_surface: Delaunay tetrahedralization failed: ") + e.what());
    }
    out_.stats.delaunay_seconds += seconds_since(t0);
    ++out_.stats.rounds;
    if (opt_.progress) opt_.progress("conform", out_.stats.rounds, 0);
    build_vertex_tets(out_.delaunay.mesh);
    for (u32 s = 0; s < subs_.size(); ++s) {
      if (!is_edge(subs_[s].u, subs_[s].v)) splits.push_back(s);
    }
    candidates.clear();
    for (u32 pid = 0; pid < patches_.size(); ++pid) {
      Patch& p = patches_[pid];
      for (u32 t = 0; 3 * t < p.tri.size(); ++t) {
        const u32* v = &p.tri[3 * t];
        if (is_face(v[0], v[1], v[2])) continue;
        bool flipped = false;
        for (u32 e = 0; e < 3 && !flipped; ++e) flipped = try_flip(pid, t, e);
        if (!flipped) candidates.push_back({pid, t});
      }
    }
    // Flips may have fixed triangles listed earlier; keep only those still missing.
    std::erase_if(candidates, [&](const std::pair<u32, u32>& c) {
      const u32* v = &patches_[c.first].tri[3 * c.second];
      return is_face(v[0], v[1], v[2]);
    });
    if (splits.empty() && candidates.empty()) return;
    rebuild_grids();
    const std::size_t before = steiner_;
    if (splits.empty()) {
      insert_facet_points(candidates, splits);
    } else {
      // Subsegments first; triangles whose subsegments are all present get their point.
      std::erase_if(candidates, [&](const std::pair<u32, u32>& c) {
        const Patch& p = patches_[c.first];
        for (int e = 0; e < 3; ++e) {
          const u32 s = p.tseg[3 * c.second + e];
          if (s != kNo && std::binary_search(splits.begin(), splits.end(), s)) return true;
        }
        return false;
      });
      insert_facet_points(candidates, splits);
    }
    apply_splits(splits);
    if (steiner_ == before) {
      // Every candidate was rejected (a duplicate circumcentre, a walk that gave up): insert
      // the centroid of the first missing triangle of each patch instead.
      std::vector<char> done(patches_.size(), 0);
      for (auto [pid, t] : candidates) {
        if (done[pid]) continue;
        done[pid] = 1;
        Patch& p = patches_[pid];
        const double* a = &xyz_[3 * std::size_t(p.tri[3 * t])];
        const double* b = &xyz_[3 * std::size_t(p.tri[3 * t + 1])];
        const double* c = &xyz_[3 * std::size_t(p.tri[3 * t + 2])];
        const double g[3] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3,
                             (a[2] + b[2] + c[2]) / 3};
        p.points.push_back(add_point(g, SurfacePointKind::Facet));
        p.dirty = true;
        ++p.steiner;
        ++out_.stats.facet_splits;
      }
      if (steiner_ == before) {
        throw ConformingError("conforming_surface: stuck: missing subsegments cannot be split; " +
                              concentration());
      }
      check_limit();
    }
    local_pass();
  }
}

void Conformer::write_output() {
  out_.triangles.clear();
  out_.triangle_facet.clear();
  out_.triangle_face.clear();
  std::size_t nt = 0;
  for (const Patch& p : patches_) nt += p.tri.size() / 3;
  out_.triangles.reserve(3 * nt);
  out_.triangle_facet.reserve(nt);
  out_.triangle_face.reserve(nt);
  for (const Patch& p : patches_) {
    for (std::size_t t = 0; 3 * t < p.tri.size(); ++t) {
      const u32* v = &p.tri[3 * t];
      // The last round's tetrahedralization (dt_) is out_.delaunay.mesh, where every triangle
      // was just found.
      out_.triangle_face.push_back(face_of(v[0], v[1], v[2]));
      if (p.proj.flip) {
        out_.triangles.insert(out_.triangles.end(), {v[0], v[2], v[1]});
      } else {
        out_.triangles.insert(out_.triangles.end(), {v[0], v[1], v[2]});
      }
      out_.triangle_facet.push_back(p.tri_facet[t]);
    }
  }
  std::vector<std::uint64_t> keys(subs_.size());
  for (std::size_t s = 0; s < subs_.size(); ++s) keys[s] = edge_key(subs_[s].u, subs_[s].v);
  std::sort(keys.begin(), keys.end());
  out_.segments.resize(2 * keys.size());
  for (std::size_t s = 0; s < keys.size(); ++s) {
    out_.segments[2 * s] = u32(keys[s] >> 32);
    out_.segments[2 * s + 1] = u32(keys[s] & 0xFFFFFFFFu);
  }
}

void Conformer::run() {
  const auto t0 = Clock::now();
  init_points();
  build_patches();
  local_pass();
  exact_rounds();
  write_output();
  // The local pass and the rounds re-triangulate patches and call the kernel: conform_seconds
  // is the rest.
  out_.stats.conform_seconds = std::max(
      0.0, seconds_since(t0) - out_.stats.triangulate_seconds - out_.stats.delaunay_seconds);
}

}  // namespace
}  // namespace conforming

ConformingSurface conforming_surface(const Plc& plc, const ConformingOptions& options) {
  plc.validate_indices();
  ConformingSurface out;
  conforming::Conformer(plc, options, out).run();
  return out;
}

}  // namespace delmesh
