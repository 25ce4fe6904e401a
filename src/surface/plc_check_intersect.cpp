/// Exact triangle-triangle intersection (closed sets) with shared-vertex rules, and an AABB
/// tree for the candidate pairs.
///
/// Two triangles that do not lie in one plane meet, if at all, along the line L where their
/// planes cross; each meets L in a segment whose ends lie on its edges. The segments overlap iff
/// an end of one lies in the other triangle, i.e. iff some edge of one triangle meets the other
/// triangle. So the test is: plane separation (orient3d of each triangle's vertices against the
/// other's plane; Devillers & Guigue 2002), then six exact edge/triangle tests; coplanar pairs are
/// projected on the coordinate plane where they do not degenerate and tested in 2D (exact:
/// dropping a coordinate does not round).
///
/// Shared vertices: with a shared vertex a (triangles abc, ade) the sets may only meet at a, and
/// they meet elsewhere iff bc meets ade or de meets abc (the segments along L both start at a);
/// with a shared edge ab (abc, abd) they meet elsewhere iff they are coplanar with c and d on
/// the same side of ab; three shared vertices mean the same triangle twice.

#include "plc_check_intersect.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "delmesh/geom/predicates.hpp"

namespace delmesh::plc_check_detail {

namespace {

using geom::orient2d;

/// geom::orient3d, except that four points in one axis-aligned plane give zero at once (the
/// predicate needs its exact stage to prove a zero; such planes are common in real inputs).
Sign orient3d(const double* a, const double* b, const double* c, const double* d) {
  for (int k = 0; k < 3; ++k) {
    if (a[k] == b[k] && a[k] == c[k] && a[k] == d[k]) return Sign::Zero;
  }
  return geom::orient3d(a, b, c, d);
}

/// Projection dropping coordinate k: (x_{k+1}, x_{k+2}).
struct P2 {
  double v[2];
};
P2 project(const double* p, int k) {
  return {{p[(k + 1) % 3], p[(k + 2) % 3]}};
}

/// orient2d, except that three points on one axis-parallel line give zero at once (the
/// predicate would prove the zero in its exact stage; such lines are common in CAD inputs).
Sign o2(const P2& a, const P2& b, const P2& c) {
  if ((a.v[0] == b.v[0] && a.v[0] == c.v[0]) || (a.v[1] == b.v[1] && a.v[1] == c.v[1]))
    return Sign::Zero;
  return orient2d(a.v, b.v, c.v);
}

/// A coordinate axis whose projection of the (non-degenerate) triangle abc has non-zero area.
int projection_axis(const double* a, const double* b, const double* c) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double n[3] = {std::fabs(uy * vz - uz * vy), std::fabs(uz * vx - ux * vz),
                       std::fabs(ux * vy - uy * vx)};
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int i, int j) { return n[i] > n[j]; });
  for (int k : order)
    if (o2(project(a, k), project(b, k), project(c, k)) != Sign::Zero) return k;
  return order[0];  // degenerate triangle: callers exclude these
}

bool on_segment_collinear(const P2& s, const P2& t, const P2& p) {
  // p is collinear with s,t: inside the closed segment iff within its box.
  for (int i = 0; i < 2; ++i)
    if (p.v[i] < std::min(s.v[i], t.v[i]) || p.v[i] > std::max(s.v[i], t.v[i])) return false;
  return true;
}

bool segments_meet_2d(const P2& s, const P2& t, const P2& u, const P2& v) {
  const Sign a = o2(s, t, u), b = o2(s, t, v);
  if (a == Sign::Zero && b == Sign::Zero) {  // collinear: overlap of the closed intervals
    return on_segment_collinear(s, t, u) || on_segment_collinear(s, t, v) ||
           on_segment_collinear(u, v, s) || on_segment_collinear(u, v, t);
  }
  if (to_int(a) * to_int(b) > 0) return false;
  const Sign c = o2(u, v, s), d = o2(u, v, t);
  return to_int(c) * to_int(d) <= 0;
}

bool point_in_triangle_2d(const P2& p, const P2& a, const P2& b, const P2& c) {
  const Sign s = o2(a, b, c);
  const Sign x = o2(a, b, p), y = o2(b, c, p), z = o2(c, a, p);
  return x != -s && y != -s && z != -s;
}

bool segment_triangle_2d(const P2& s, const P2& t, const P2& a, const P2& b, const P2& c) {
  return point_in_triangle_2d(s, a, b, c) || point_in_triangle_2d(t, a, b, c) ||
         segments_meet_2d(s, t, a, b) || segments_meet_2d(s, t, b, c) ||
         segments_meet_2d(s, t, c, a);
}

bool triangles_2d(const P2* p, const P2* q) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet_2d(p[i], p[(i + 1) % 3], q[j], q[(j + 1) % 3])) return true;
  return point_in_triangle_2d(p[0], q[0], q[1], q[2]) ||
         point_in_triangle_2d(q[0], p[0], p[1], p[2]);
}

/// The sign of orient3d(a, b, c, d) when geom::orient3d's floating-point filter decides it,
/// else 0 (undecided: the exact stage would be needed, as for every zero). The same filter and
/// bound as the predicate, so a decided sign is the exact one.
int orient3d_filtered(const double* a, const double* b, const double* c, const double* d) {
  const double px = b[0] - a[0], py = b[1] - a[1], pz = b[2] - a[2];
  const double qx = c[0] - a[0], qy = c[1] - a[1], qz = c[2] - a[2];
  const double rx = d[0] - a[0], ry = d[1] - a[1], rz = d[2] - a[2];
  const double det =
      (px * (qy * rz - qz * ry) - py * (qx * rz - qz * rx)) + pz * (qx * ry - qy * rx);
  const double mx = std::max({std::fabs(px), std::fabs(qx), std::fabs(rx)});
  const double my = std::max({std::fabs(py), std::fabs(qy), std::fabs(ry)});
  const double mz = std::max({std::fabs(pz), std::fabs(qz), std::fabs(rz)});
  const double bound = geom::detail::kOrient3dBound * mx * my * mz;
  return static_cast<int>(det > bound) - static_cast<int>(det < -bound);
}

/// A cheap proof that triangles p and q (vertex indices, coordinates `pt`) meet at most in their
/// shared vertices and their shared edge; false when it finds none (then the full test decides).
///
/// Project both on the coordinate plane dropping axis k, where p does not degenerate, so the
/// projection is one-to-one on p. If the line through an edge uv of one triangle has that
/// triangle's third vertex strictly on one side and every vertex of the other triangle strictly
/// on the other side or equal (as an index) to u or v, the projections meet only in the hull H
/// of the shared vertices on that line; a common point x of the 3D triangles projects into the
/// projection of H, and as H lies in p and the projection is one-to-one on p, x lies in H: a
/// shared vertex or the shared edge. All signs are exact orient2d on unrounded coordinates.
/// Neighbours in a surface mesh (a shared edge with the apexes on opposite sides, two wedges
/// of one fan) are almost always separated by one of their edges, coplanar or not, where the
/// 3D test would prove orient3d zeros in exact arithmetic.
bool separated_in_projection(const double* points, const std::uint32_t* p, const std::uint32_t* q,
                             int k) {
  P2 a[3], b[3];
  for (int i = 0; i < 3; ++i) {
    a[i] = project(points + 3 * std::size_t(p[i]), k);
    b[i] = project(points + 3 * std::size_t(q[i]), k);
  }
  // Edge (i, i+1) of triangle t (0: p, 1: q) against the other triangle.
  auto separates = [&](const P2* t, const std::uint32_t* tv, const P2* o, const std::uint32_t* ov,
                       int i) {
    const int j = (i + 1) % 3, w = (i + 2) % 3;
    const Sign s = o2(t[i], t[j], t[w]);
    if (s == Sign::Zero) return false;
    for (int m = 0; m < 3; ++m) {
      if (ov[m] == tv[i] || ov[m] == tv[j]) continue;
      if (o2(t[i], t[j], o[m]) != -s) return false;
    }
    return true;
  };
  for (int i = 0; i < 3; ++i) {
    if (separates(a, p, b, q, i) || separates(b, q, a, p, i)) return true;
  }
  return false;
}

/// Closed segment st against closed triangle abc (non-degenerate), 3D, given the sides of s
/// and t of the plane abc: os = orient3d(a, b, c, s), ot = orient3d(a, b, c, t).
bool segment_triangle(const double* s, const double* t, const double* a, const double* b,
                      const double* c, Sign os, Sign ot) {
  if (os == ot && os != Sign::Zero) return false;
  if (os == Sign::Zero && ot == Sign::Zero) {
    const int k = projection_axis(a, b, c);
    return segment_triangle_2d(project(s, k), project(t, k), project(a, k), project(b, k),
                               project(c, k));
  }
  // The line st crosses the plane (at s, t or between): inside iff on one side of all edges.
  const Sign x = orient3d(s, t, a, b), y = orient3d(s, t, b, c), z = orient3d(s, t, c, a);
  const bool pos = x == Sign::Positive || y == Sign::Positive || z == Sign::Positive;
  const bool neg = x == Sign::Negative || y == Sign::Negative || z == Sign::Negative;
  return !(pos && neg);
}

/// Closed segment st against closed triangle abc (non-degenerate), 3D.
bool segment_triangle(const double* s, const double* t, const double* a, const double* b,
                      const double* c) {
  return segment_triangle(s, t, a, b, c, orient3d(a, b, c, s), orient3d(a, b, c, t));
}

bool disjoint_triangles_meet(const double* const* p, const double* const* q) {
  Sign sp[3], sq[3];
  for (int i = 0; i < 3; ++i) sp[i] = orient3d(q[0], q[1], q[2], p[i]);
  if (sp[0] == sp[1] && sp[1] == sp[2] && sp[0] != Sign::Zero) return false;
  if (sp[0] == Sign::Zero && sp[1] == Sign::Zero && sp[2] == Sign::Zero) {
    const int k = projection_axis(q[0], q[1], q[2]);
    P2 a[3], b[3];
    for (int i = 0; i < 3; ++i) a[i] = project(p[i], k), b[i] = project(q[i], k);
    return triangles_2d(a, b);
  }
  for (int i = 0; i < 3; ++i) sq[i] = orient3d(p[0], p[1], p[2], q[i]);
  if (sq[0] == sq[1] && sq[1] == sq[2] && sq[0] != Sign::Zero) return false;
  // The sides of the edges' ends are known: no predicate twice (zeros need the exact stage).
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    if (segment_triangle(p[i], p[j], q[0], q[1], q[2], sp[i], sp[j])) return true;
    if (segment_triangle(q[i], q[j], p[0], p[1], p[2], sq[i], sq[j])) return true;
  }
  return false;
}

}  // namespace

bool triangles_intersect_improperly_exact(const double* points, const std::uint32_t* p,
                                          const std::uint32_t* q) {
  auto pt = [points](std::uint32_t v) { return points + 3 * std::size_t(v); };
  // Which vertices are shared: match[i] = index in q of p[i], or -1.
  int match[3], shared = 0;
  for (int i = 0; i < 3; ++i) {
    match[i] = -1;
    for (int j = 0; j < 3; ++j)
      if (p[i] == q[j]) match[i] = j;
    if (match[i] >= 0) ++shared;
  }
  if (shared == 3) return true;
  if (shared == 0) {
    const double* a[3] = {pt(p[0]), pt(p[1]), pt(p[2])};
    const double* b[3] = {pt(q[0]), pt(q[1]), pt(q[2])};
    return disjoint_triangles_meet(a, b);
  }
  if (shared == 1) {
    int i = match[0] >= 0 ? 0 : (match[1] >= 0 ? 1 : 2);
    int j = match[i];
    const double* a = pt(p[i]);
    const double* b = pt(p[(i + 1) % 3]);
    const double* c = pt(p[(i + 2) % 3]);
    const double* d = pt(q[(j + 1) % 3]);
    const double* e = pt(q[(j + 2) % 3]);
    const Sign ob = orient3d(a, d, e, b), oc = orient3d(a, d, e, c);
    if (segment_triangle(b, c, a, d, e, ob, oc)) return true;
    // b and c in the plane ade: the triangles are coplanar, and so are d and e with abc.
    if (ob == Sign::Zero && oc == Sign::Zero) {
      return segment_triangle(d, e, a, b, c, Sign::Zero, Sign::Zero);
    }
    return segment_triangle(d, e, a, b, c);
  }
  // shared == 2: the edge ab, apexes c (of p) and d (of q).
  int ic = match[0] < 0 ? 0 : (match[1] < 0 ? 1 : 2);
  const double* a = pt(p[(ic + 1) % 3]);
  const double* b = pt(p[(ic + 2) % 3]);
  const double* c = pt(p[ic]);
  const double* d = nullptr;
  for (int j = 0; j < 3; ++j)
    if (q[j] != p[0] && q[j] != p[1] && q[j] != p[2]) d = pt(q[j]);
  if (orient3d(a, b, c, d) != Sign::Zero) return false;
  const int k = projection_axis(a, b, c);
  const P2 pa = project(a, k), pb = project(b, k);
  return o2(pa, pb, project(c, k)) == o2(pa, pb, project(d, k));
}

bool triangles_intersect_improperly(const double* points, const std::uint32_t* p,
                                    const std::uint32_t* q) {
  auto pt = [points](std::uint32_t v) { return points + 3 * std::size_t(v); };
  int shared = 0;
  for (int i = 0; i < 3; ++i) shared += (p[i] == q[0]) + (p[i] == q[1]) + (p[i] == q[2]);
  // Plane sides decided by the floating-point filter alone: one triangle strictly on one side
  // of the other's plane, except for shared vertices (which lie on it), meets that plane, and
  // so the other triangle, only in shared vertices.
  auto off_plane = [&](const std::uint32_t* t, const std::uint32_t* o) {
    int side = 0;
    for (int m = 0; m < 3; ++m) {
      if (o[m] == t[0] || o[m] == t[1] || o[m] == t[2]) continue;
      const int s = orient3d_filtered(pt(t[0]), pt(t[1]), pt(t[2]), pt(o[m]));
      if (s == 0 || (side != 0 && s != side)) return false;
      side = s;
    }
    return side != 0;
  };
  if (shared < 3) {
    if (off_plane(q, p) || off_plane(p, q)) return false;
    const double *a = pt(p[0]), *b = pt(p[1]), *c = pt(p[2]);
    if (separated_in_projection(points, p, q, projection_axis(a, b, c))) return false;
  }
  return triangles_intersect_improperly_exact(points, p, q);
}

namespace {

struct Box {
  double lo[3], hi[3];
};

/// Without early exits: the six comparisons are cheaper than the branches they would take,
/// which the leaf pairs of a surface mesh mispredict often.
bool overlap(const Box& a, const Box& b) {
  const bool apart = (a.hi[0] < b.lo[0]) | (b.hi[0] < a.lo[0]) | (a.hi[1] < b.lo[1]) |
                     (b.hi[1] < a.lo[1]) | (a.hi[2] < b.lo[2]) | (b.hi[2] < a.lo[2]);
  return !apart;
}

/// Binary AABB tree over triangle boxes; leaves hold up to kLeaf triangles of `order`.
class AabbTree {
 public:
  static constexpr std::uint32_t kLeaf = 4;

  /// The tree over the boxes of `triangles` (3 vertex indices each into `points`). Boxes are
  /// computed where needed (the centres first, the leaves' boxes at the end), not stored per
  /// triangle.
  AabbTree(const double* points, const std::vector<std::uint32_t>& triangles)
      : points_(points), triangles_(triangles), leaf_first_(triangles.size() / 3) {
    // Filled in one pass (no value-initialization first: the items are 56 bytes each).
    const std::size_t n = triangles.size() / 3;
    items_.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      items_.push_back({box_of(i), static_cast<std::uint32_t>(i)});
    nodes_.reserve(2 * items_.size() / kLeaf + 2);
    if (!items_.empty()) {
      nodes_.emplace_back();
      build(0, 0, static_cast<std::uint32_t>(items_.size()));
    }
  }

  /// The bounding box of triangle t.
  Box box_of(std::size_t t) const {
    const double* a = points_ + 3 * std::size_t(triangles_[3 * t]);
    Box b;
    for (int k = 0; k < 3; ++k) b.lo[k] = b.hi[k] = a[k];
    for (int c = 1; c < 3; ++c) {
      const double* p = points_ + 3 * std::size_t(triangles_[3 * t + c]);
      for (int k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], p[k]);
        b.hi[k] = std::max(b.hi[k], p[k]);
      }
    }
    return b;
  }

  /// Calls visit(i, j) once for every unordered pair of triangles i != j whose boxes overlap,
  /// by a simultaneous descent of the tree against itself (a node pair is split only while the
  /// two boxes overlap; a node against itself splits into its two children against themselves
  /// and against each other).
  template <class F>
  void overlapping_pairs(F&& visit) {
    if (nodes_.empty()) return;
    std::vector<std::pair<std::uint32_t, std::uint32_t>>& stack = pair_stack_;
    stack.clear();
    stack.push_back({0, 0});
    auto leaf_pairs = [&](const Node& x, const Node& y) {
      for (std::uint32_t i = x.first; i < x.first + x.count; ++i) {
        const Box& bi = items_[i].box;
        for (std::uint32_t j = y.first; j < y.first + y.count; ++j)
          if (overlap(bi, items_[j].box)) visit(i, j);
      }
    };
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      const Node& x = nodes_[a];
      if (a == b) {
        if (x.count > 0) {
          for (std::uint32_t i = x.first; i < x.first + x.count; ++i)
            for (std::uint32_t j = i + 1; j < x.first + x.count; ++j)
              if (overlap(items_[i].box, items_[j].box)) visit(i, j);
        } else {
          stack.push_back({x.first, x.first});
          stack.push_back({x.first + 1, x.first + 1});
          stack.push_back({x.first, x.first + 1});
        }
        continue;
      }
      const Node& y = nodes_[b];
      if (!overlap(x.box, y.box)) continue;
      if (x.count > 0 && y.count > 0) {
        leaf_pairs(x, y);
      } else if (y.count > 0 || (x.count == 0 && x.size >= y.size)) {
        stack.push_back({x.first, b});
        stack.push_back({x.first + 1, b});
      } else {
        stack.push_back({a, y.first});
        stack.push_back({a, y.first + 1});
      }
    }
  }

  /// Position k's triangle id, and the first position of the leaf holding position k.
  std::uint32_t id_at(std::uint32_t k) const { return items_[k].id; }
  std::uint32_t leaf_first(std::uint32_t k) const { return leaf_first_[k]; }

 private:
  struct Node {
    Box box;
    std::uint32_t first = 0;  ///< leaf: first position in items_; inner: left child (right = +1)
    std::uint32_t count = 0;  ///< leaf: number of triangles; inner: 0
    std::uint32_t size = 0;   ///< the number of triangles below the node
  };

  /// Splits [begin, end) at the median centre along the axis of widest centre spread. The
  /// centres travel with their ids (one contiguous array, no indirection); a node's box is the
  /// union of its children's, filled in after them.
  void build(std::uint32_t id, std::uint32_t begin, std::uint32_t end) {
    nodes_[id].size = end - begin;
    if (end - begin <= kLeaf) {
      Box box = items_[begin].box;
      for (std::uint32_t i = begin; i < end; ++i) {
        const Box& b = items_[i].box;
        leaf_first_[i] = begin;
        for (int k = 0; k < 3; ++k) {
          box.lo[k] = std::min(box.lo[k], b.lo[k]);
          box.hi[k] = std::max(box.hi[k], b.hi[k]);
        }
      }
      nodes_[id].box = box;
      nodes_[id].first = begin;
      nodes_[id].count = end - begin;
      return;
    }
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) lo[k] = hi[k] = items_[begin].centre(k);
    for (std::uint32_t i = begin + 1; i < end; ++i) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], items_[i].centre(k));
        hi[k] = std::max(hi[k], items_[i].centre(k));
      }
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(
        items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
        [axis](const Item& a, const Item& b) { return a.centre(axis) < b.centre(axis); });
    // Children are a consecutive pair, so an inner node stores one index.
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[id].first = left;
    nodes_[id].count = 0;
    build(left, begin, mid);
    build(left + 1, mid, end);
    Box box = nodes_[left].box;
    const Box& r = nodes_[left + 1].box;
    for (int k = 0; k < 3; ++k) {
      box.lo[k] = std::min(box.lo[k], r.lo[k]);
      box.hi[k] = std::max(box.hi[k], r.hi[k]);
    }
    nodes_[id].box = box;
  }

  struct Item {
    Box box;  ///< the triangle's box
    std::uint32_t id;
    double centre(int k) const { return 0.5 * box.lo[k] + 0.5 * box.hi[k]; }
  };

  const double* points_;
  const std::vector<std::uint32_t>& triangles_;
  std::vector<Item> items_;  ///< the triangles and their boxes, in leaf order
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> leaf_first_;  ///< per position: the first position of its leaf
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pair_stack_;
};

}  // namespace

std::size_t find_intersecting_triangles(
    const double* points, const std::vector<std::uint32_t>& triangles,
    const std::vector<std::uint32_t>& group,
    const std::function<void(std::uint32_t, std::uint32_t)>& report) {
  AabbTree tree(points, triangles);
  // Intersecting pairs are rare (an input that fails), but reported in one fixed order: by the
  // leaf position of the smaller id, then the leaves of the larger id from the last to the
  // first, then its position (the order of one query per triangle, in leaf order, for the
  // triangles of larger id, walking the tree's right children first).
  struct Hit {
    std::uint32_t pos_i, leaf_j, pos_j;
  };
  std::vector<Hit> hits;
  std::size_t tested = 0;
  tree.overlapping_pairs([&](std::uint32_t ki, std::uint32_t kj) {
    std::uint32_t i = tree.id_at(ki), j = tree.id_at(kj);
    if (i > j) std::swap(i, j), std::swap(ki, kj);
    if (group[i] == group[j]) return;
    ++tested;
    if (triangles_intersect_improperly(points, &triangles[3 * std::size_t(i)],
                                       &triangles[3 * std::size_t(j)]))
      hits.push_back({ki, tree.leaf_first(kj), kj});
  });
  std::sort(hits.begin(), hits.end(), [](const Hit& x, const Hit& y) {
    if (x.pos_i != y.pos_i) return x.pos_i < y.pos_i;
    if (x.leaf_j != y.leaf_j) return x.leaf_j > y.leaf_j;
    return x.pos_j < y.pos_j;
  });
  for (const Hit& h : hits) report(tree.id_at(h.pos_i), tree.id_at(h.pos_j));
  return tested;
}

}  // namespace delmesh::plc_check_detail
