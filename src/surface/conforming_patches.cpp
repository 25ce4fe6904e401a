/// \file
/// Conforming surface setup: the facets joined into planar (or near-flat) patches across
/// flippable edges, their projections, the feature edges and their first subsegments.
/// docs/surface.md, "Edge classes and patches".

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/surface/facet_triangulation.hpp"
#include "surface/conforming_surface_impl.hpp"

namespace delmesh::conforming {
namespace {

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
    for (std::size_t i = 0; i < uses.size(); ++i)
      groups += i == 0 || uses[i].key != uses[i - 1].key;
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

}  // namespace delmesh::conforming
