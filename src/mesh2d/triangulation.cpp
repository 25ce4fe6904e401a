/// Triangulation storage, Lawson insertion, walks and constrained segments (triangulation.hpp).

#include "mesh2d/triangulation.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "delmesh/mesh2d/triangulate.hpp"

namespace delmesh::mesh2d::detail {

using delmesh::Sign;

namespace {

Sign orient(const double* a, const double* b, const double* c) {
  return geom::orient2d(a, b, c);
}

/// Is p strictly between a and b, for p on the line ab.
bool strictly_between(const double* a, const double* b, const double* p) {
  if (a[0] != b[0]) {
    return (a[0] < p[0] && p[0] < b[0]) || (b[0] < p[0] && p[0] < a[0]);
  }
  return (a[1] < p[1] && p[1] < b[1]) || (b[1] < p[1] && p[1] < a[1]);
}

}  // namespace

Index Triangulation::add_vertex(double x, double y, VertexKind kind, Index on_segment) {
  xy.push_back(x);
  xy.push_back(y);
  vtri.push_back(kNone);
  vkind.push_back(kind);
  vseg.push_back(on_segment);
  return static_cast<Index>(vtri.size() - 1);
}

Index Triangulation::alloc_slot() {
  if (!free_.empty()) {
    const Index t = free_.back();
    free_.pop_back();
    return t;
  }
  const Index t = static_cast<Index>(tag.size());
  for (int i = 0; i < 3; ++i) {
    tv.push_back(kNone);
    adj.push_back(kNone);
    seg.push_back(kNoSegment);
  }
  tag.push_back(kDead);
  return t;
}

Index Triangulation::new_triangle(Index a, Index b, Index c, int t_tag) {
  const Index t = alloc_slot();
  if (txn_) log_alloc_.push_back(t);
  tv[3 * t] = a;
  tv[3 * t + 1] = b;
  tv[3 * t + 2] = c;
  seg[3 * t] = seg[3 * t + 1] = seg[3 * t + 2] = kNoSegment;
  adj[3 * t] = adj[3 * t + 1] = adj[3 * t + 2] = kNone;
  tag[t] = t_tag;
  set_vtri(a, t);
  set_vtri(b, t);
  set_vtri(c, t);
  last_ = t;
  return t;
}

void Triangulation::free_triangle(Index t) {
  tag[t] = kDead;
  free_.push_back(t);
}

void Triangulation::set_vtri(Index v, Index t) {
  if (v == kGhost) return;
  if (txn_) log_vtri_.emplace_back(v, vtri[v]);
  vtri[v] = t;
}

void Triangulation::save(Index t) {
  if (!txn_) return;
  Snapshot s;
  s.slot = t;
  for (int i = 0; i < 3; ++i) {
    s.v[i] = tv[3 * t + i];
    s.a[i] = adj[3 * t + i];
    s.s[i] = seg[3 * t + i];
  }
  s.tag = tag[t];
  log_.push_back(s);
}

void Triangulation::begin_transaction() {
  txn_ = true;
  log_.clear();
  log_alloc_.clear();
  log_vtri_.clear();
  txn_vertices_ = num_vertices();
}

void Triangulation::commit() {
  txn_ = false;
}

void Triangulation::rollback() {
  txn_ = false;
  for (std::size_t k = log_.size(); k-- > 0;) {
    const Snapshot& s = log_[k];
    for (int i = 0; i < 3; ++i) {
      tv[3 * s.slot + i] = s.v[i];
      adj[3 * s.slot + i] = s.a[i];
      seg[3 * s.slot + i] = s.s[i];
    }
    tag[s.slot] = s.tag;
  }
  for (std::size_t k = log_alloc_.size(); k-- > 0;) free_triangle(log_alloc_[k]);
  for (std::size_t k = log_vtri_.size(); k-- > 0;) {
    if (log_vtri_[k].first < vtri.size()) vtri[log_vtri_[k].first] = log_vtri_[k].second;
  }
  xy.resize(2 * txn_vertices_);
  vtri.resize(txn_vertices_);
  vkind.resize(txn_vertices_);
  vseg.resize(txn_vertices_);
  last_ = kNone;
}

bool Triangulation::in_circle(Index h) const {
  const Index t = h / 3;
  const Index o = adj[h];
  const Index q = tv[o];
  if (q == kGhost) return false;
  const Index a = tv[3 * t], b = tv[3 * t + 1], c = tv[3 * t + 2];
  if (a == kGhost || b == kGhost || c == kGhost) {
    if (hull_frozen_) return false;
    // Ghost (x, y, G): inside iff q is left of x->y, or on the open segment xy.
    Index x, y;
    if (a == kGhost) {
      x = b, y = c;
    } else if (b == kGhost) {
      x = c, y = a;
    } else {
      x = a, y = b;
    }
    const Sign s = orient(pt(x), pt(y), pt(q));
    if (s == Sign::Positive) return true;
    return s == Sign::Zero && strictly_between(pt(x), pt(y), pt(q));
  }
  // The inline filter decides almost every call; ties go to the symbolic perturbation.
  const Sign s = geom::incircle(pt(a), pt(b), pt(c), pt(q));
  if (s != Sign::Zero) return s == Sign::Positive;
  return geom::incircle_sos(pt(a), pt(b), pt(c), pt(q), a, b, c, q) == Sign::Positive;
}

void Triangulation::flip(Index h) {
  // t = (p, a, b) with p opposite h; t2 = (q, b, a) with q opposite h2.
  // After: t = (p, a, q), t2 = (q, b, p).
  const Index t = h / 3, i = h % 3;
  const Index h2 = adj[h];
  const Index t2 = h2 / 3, j = h2 % 3;
  const Index p = tv[h], a = tv[3 * t + next3(i)], b = tv[3 * t + prev3(i)];
  const Index q = tv[h2];
  const Index n_bp = adj[3 * t + next3(i)], n_pa = adj[3 * t + prev3(i)];
  const Index n_aq = adj[3 * t2 + next3(j)], n_qb = adj[3 * t2 + prev3(j)];
  const int s_bp = seg[3 * t + next3(i)], s_pa = seg[3 * t + prev3(i)];
  const int s_aq = seg[3 * t2 + next3(j)], s_qb = seg[3 * t2 + prev3(j)];
  if (txn_) {
    save(t);
    save(t2);
    save(n_bp / 3);
    save(n_pa / 3);
    save(n_aq / 3);
    save(n_qb / 3);
  }
  tv[3 * t] = p, tv[3 * t + 1] = a, tv[3 * t + 2] = q;
  tv[3 * t2] = q, tv[3 * t2 + 1] = b, tv[3 * t2 + 2] = p;
  link(3 * t, n_aq);
  seg[3 * t] = s_aq;
  link(3 * t + 1, 3 * t2 + 1);
  seg[3 * t + 1] = seg[3 * t2 + 1] = kNoSegment;
  link(3 * t + 2, n_pa);
  seg[3 * t + 2] = s_pa;
  link(3 * t2, n_bp);
  seg[3 * t2] = s_bp;
  link(3 * t2 + 2, n_qb);
  seg[3 * t2 + 2] = s_qb;
  // p and q are in both triangles still; a left t2 and b left t.
  set_vtri(a, t);
  set_vtri(b, t2);
}

void Triangulation::legalize(Index v) {
  while (!flip_stack.empty()) {
    const Index h = flip_stack.back();
    flip_stack.pop_back();
    const Index t = h / 3;
    if (tv[h] != v || seg[h] != kNoSegment) continue;
    if (!in_circle(h)) continue;
    const Index t2 = adj[h] / 3;
    flip(h);
    // New edges opposite v: in t = (v, a, q) edge 0; in t2 = (q, b, v) edge 2.
    flip_stack.push_back(3 * t);
    flip_stack.push_back(3 * t2 + 2);
  }
}

void Triangulation::insert_in_triangle(Index t, Index v) {
  // t = (a, b, c) becomes (v, b, c) in t, (v, c, a) in t1, (v, a, b) in t2.
  save(t);
  const Index a = tv[3 * t], b = tv[3 * t + 1], c = tv[3 * t + 2];
  const Index na = adj[3 * t], nb = adj[3 * t + 1], nc = adj[3 * t + 2];
  const int sa = seg[3 * t], sb = seg[3 * t + 1], sc = seg[3 * t + 2];
  const int tg = tag[t];
  if (txn_) {
    save(nb / 3);
    save(nc / 3);
  }
  const Index t1 = new_triangle(v, c, a, tg);
  const Index t2 = new_triangle(v, a, b, tg);
  tv[3 * t] = v;
  seg[3 * t + 1] = seg[3 * t + 2] = kNoSegment;
  set_vtri(v, t);
  set_vtri(b, t);
  set_vtri(c, t);
  // t: edge 0 (b, c) keeps na; edge 1 (c, v) with t1 edge 2 (v, c); edge 2 (v, b) with t2 edge 1.
  link(3 * t, na);
  seg[3 * t] = sa;
  link(3 * t + 1, 3 * t1 + 2);
  link(3 * t + 2, 3 * t2 + 1);
  // t1 = (v, c, a): edge 0 (c, a) = old edge 1; edge 1 (a, v) with t2 edge 2 (v, a).
  link(3 * t1, nb);
  seg[3 * t1] = sb;
  link(3 * t1 + 1, 3 * t2 + 2);
  // t2 = (v, a, b): edge 0 (a, b) = old edge 2.
  link(3 * t2, nc);
  seg[3 * t2] = sc;
  flip_stack.clear();
  flip_stack.push_back(3 * t);
  flip_stack.push_back(3 * t1);
  flip_stack.push_back(3 * t2);
  legalize(v);
}

void Triangulation::insert_on_edge(Index h, Index v) {
  // t1 = (a, u, w) with h opposite a (edge u->w); t2 = (b, w, u) across.
  // Result: t1 = (a, u, v), n1 = (a, v, w), t2 = (b, w, v), n2 = (b, v, u).
  const Index t1 = h / 3, i = h % 3;
  const Index h2 = adj[h];
  const Index t2 = h2 / 3, j = h2 % 3;
  const Index a = tv[h], u = tv[3 * t1 + next3(i)], w = tv[3 * t1 + prev3(i)];
  const Index b = tv[h2];
  const int s_uw = seg[h];
  const Index n_wa = adj[3 * t1 + next3(i)], n_au = adj[3 * t1 + prev3(i)];
  const int s_wa = seg[3 * t1 + next3(i)], s_au = seg[3 * t1 + prev3(i)];
  const Index n_ub = adj[3 * t2 + next3(j)], n_bw = adj[3 * t2 + prev3(j)];
  const int s_ub = seg[3 * t2 + next3(j)], s_bw = seg[3 * t2 + prev3(j)];
  const int tag1 = tag[t1], tag2 = tag[t2];
  if (txn_) {
    save(t1);
    save(t2);
    save(n_wa / 3);
    save(n_au / 3);
    save(n_ub / 3);
    save(n_bw / 3);
  }
  const Index m1 = new_triangle(a, v, w, tag1);
  const Index m2 = new_triangle(b, v, u, tag2);
  tv[3 * t1] = a, tv[3 * t1 + 1] = u, tv[3 * t1 + 2] = v;
  tv[3 * t2] = b, tv[3 * t2 + 1] = w, tv[3 * t2 + 2] = v;
  set_vtri(a, t1);
  set_vtri(u, t1);
  set_vtri(v, t1);
  set_vtri(b, t2);
  set_vtri(w, t2);
  // t1 = (a, u, v): e0 (u, v) with n2 e0? n2 = (b, v, u): e0 = (v, u). Yes.
  link(3 * t1, 3 * m2);
  seg[3 * t1] = seg[3 * m2] = s_uw;
  link(3 * t1 + 1, 3 * m1 + 2);  // (v, a) with m1 e2 (a, v)
  seg[3 * t1 + 1] = seg[3 * m1 + 2] = kNoSegment;
  link(3 * t1 + 2, n_au);  // (a, u)
  seg[3 * t1 + 2] = s_au;
  // m1 = (a, v, w): e0 (v, w) with t2 e0? t2 = (b, w, v): e0 = (w, v). Yes.
  link(3 * m1, 3 * t2);
  seg[3 * m1] = seg[3 * t2] = s_uw;
  link(3 * m1 + 1, n_wa);  // (w, a)
  seg[3 * m1 + 1] = s_wa;
  // t2 = (b, w, v): e1 (v, b) with m2 e2 (b, v).
  link(3 * t2 + 1, 3 * m2 + 2);
  seg[3 * t2 + 1] = seg[3 * m2 + 2] = kNoSegment;
  link(3 * t2 + 2, n_bw);  // (b, w)
  seg[3 * t2 + 2] = s_bw;
  link(3 * m2 + 1, n_ub);  // (u, b)
  seg[3 * m2 + 1] = s_ub;
  // The edges opposite v.
  flip_stack.clear();
  flip_stack.push_back(3 * t1 + 2);
  flip_stack.push_back(3 * m1 + 1);
  flip_stack.push_back(3 * t2 + 2);
  flip_stack.push_back(3 * m2 + 1);
  legalize(v);
}

Triangulation::Location Triangulation::locate(const double* p, Index start) const {
  Index t = start;
  if (t == kNone || !alive(t)) t = last_;
  if (t == kNone || !alive(t)) {
    for (t = 0; t < num_slots() && (!alive(t) || ghost(t)); ++t) {
    }
  }
  if (ghost(t)) {
    for (int i = 0; i < 3; ++i) {
      const Index n = adj[3 * t + i] / 3;
      if (!ghost(n)) {
        t = n;
        break;
      }
    }
  }
  std::uint32_t rng = 0x9E3779B9u ^ static_cast<std::uint32_t>(t);
  for (;;) {
    // t is real here.
    rng = rng * 1664525u + 1013904223u;
    const Index r = (rng >> 16) % 3;
    bool moved = false;
    Index zero_edge = kNone;
    for (Index k = 0; k < 3; ++k) {
      const Index i = (r + k) % 3;
      const Index a = tv[3 * t + next3(i)], b = tv[3 * t + prev3(i)];
      const Sign s = orient(pt(a), pt(b), p);
      if (s == Sign::Negative) {
        const Index n = adj[3 * t + i] / 3;
        if (ghost(n)) return Location{n, kNone, kNone};
        t = n;
        moved = true;
        break;
      }
      if (s == Sign::Zero) zero_edge = 3 * t + i;
    }
    if (moved) continue;
    Location loc;
    loc.tri = t;
    for (int k = 0; k < 3; ++k) {
      const Index v = tv[3 * t + k];
      if (pt(v)[0] == p[0] && pt(v)[1] == p[1]) {
        loc.vertex = v;
        return loc;
      }
    }
    loc.edge = zero_edge;
    return loc;
  }
}

Triangulation::Walk Triangulation::walk_straight(Index start, const double* from,
                                                 const double* p) const {
  // Sides of the line from->p; a vertex on it counts as left (a consistent symbolic shift).
  auto left = [&](Index v) { return orient(from, p, pt(v)) != Sign::Negative; };
  Walk w;
  Index t = start;
  // Exit edge of the first triangle: from a right vertex to a left vertex in CCW order.
  Index exit = kNone;
  for (Index i = 0; i < 3; ++i) {
    const Index a = tv[3 * t + next3(i)], b = tv[3 * t + prev3(i)];
    if (!left(a) && left(b)) exit = 3 * t + i;
  }
  if (exit == kNone) return w;
  for (std::size_t steps = 0; steps < 4 * num_slots() + 16; ++steps) {
    const Index a = org(exit), b = dst(exit);
    if (orient(pt(a), pt(b), p) != Sign::Negative) {
      w.tri = exit / 3;
      return w;
    }
    if (seg[exit] != kNoSegment) {
      w.blocked = exit;
      return w;
    }
    const Index h2 = adj[exit];
    const Index t2 = h2 / 3, j = h2 % 3;
    if (ghost(t2)) return w;
    // Entry edge (x, y) of t2 = (v, x, y): x left, y right.
    const Index v = tv[h2];
    exit = left(v) ? 3 * t2 + next3(j) : 3 * t2 + prev3(j);
  }
  return w;
}

Index Triangulation::find_edge(Index a, Index b) const {
  const Index t0 = vtri[a];
  if (t0 == kNone) return kNone;
  Index t = t0;
  // Rotate around a over all triangles (including ghosts).
  for (std::size_t guard = 0; guard < num_slots() + 3; ++guard) {
    Index k = 0;
    while (tv[3 * t + k] != a) ++k;
    const Index u = tv[3 * t + next3(k)];
    if (u == b) return 3 * t + prev3(k);  // edge (a, u) is opposite the third vertex
    // Next triangle counterclockwise around a: across the edge (a, w) opposite u.
    t = adj[3 * t + next3(k)] / 3;
    if (t == t0) break;
  }
  return kNone;
}

void Triangulation::build_delaunay(const std::vector<Index>& order, std::vector<Index>& dup) {
  dup.assign(num_vertices(), kNone);
  // 2n triangles (ghosts included) for n points; refinement grows from there.
  const std::size_t slots = 2 * num_vertices() + 8;
  tv.reserve(3 * slots);
  adj.reserve(3 * slots);
  seg.reserve(3 * slots);
  tag.reserve(slots);
  // Seed: the first two distinct points and the first point not collinear with them.
  std::size_t n = order.size();
  if (n < 3) throw Input2DError("triangulate: fewer than three points", ErrorKind::Degenerate);
  const Index a = order[0];
  std::size_t ib = 1;
  while (ib < n && pt(order[ib])[0] == pt(a)[0] && pt(order[ib])[1] == pt(a)[1]) ++ib;
  if (ib == n) throw Input2DError("triangulate: all points coincide", ErrorKind::Degenerate);
  const Index b = order[ib];
  std::size_t ic = ib + 1;
  Sign s = Sign::Zero;
  while (ic < n && (s = orient(pt(a), pt(b), pt(order[ic]))) == Sign::Zero) ++ic;
  if (ic == n) throw Input2DError("triangulate: all points are collinear", ErrorKind::Degenerate);
  Index c = order[ic];
  Index p0 = a, p1 = b, p2 = c;
  if (s == Sign::Negative) std::swap(p1, p2);
  const Index t = new_triangle(p0, p1, p2, 0);
  const Index g0 = new_triangle(p2, p1, kGhost, kOutside);  // across e0 (p1, p2)
  const Index g1 = new_triangle(p0, p2, kGhost, kOutside);  // across e1 (p2, p0)
  const Index g2 = new_triangle(p1, p0, kGhost, kOutside);  // across e2 (p0, p1)
  link(3 * t, 3 * g0 + 2);
  link(3 * t + 1, 3 * g1 + 2);
  link(3 * t + 2, 3 * g2 + 2);
  // Ghost (x, y, G): e0 = (y, G), e1 = (G, x). Neighbouring ghosts share the hull vertex.
  // g0 = (p2, p1, G), g1 = (p0, p2, G), g2 = (p1, p0, G).
  link(3 * g0, 3 * g2 + 1);  // (p1, G) with (G, p1)
  link(3 * g1, 3 * g0 + 1);  // (p2, G) with (G, p2)
  link(3 * g2, 3 * g1 + 1);  // (p0, G) with (G, p0)
  last_ = t;
  for (std::size_t k = 1; k < n; ++k) {
    if (k == ib || k == ic) continue;
    const Index v = order[k];
    const Location loc = locate(pt(v), last_);
    if (loc.vertex != kNone) {
      dup[v] = loc.vertex;
      continue;
    }
    if (loc.edge != kNone) {
      insert_on_edge(loc.edge, v);
    } else {
      insert_in_triangle(loc.tri, v);
    }
    last_ = vtri[v];
  }
  hull_frozen_ = true;
}

namespace {

/// Anglada (1997): the constrained Delaunay triangulation of the pseudo-polygon formed by the
/// edge a->b and the chain (on its left, ordered from a to b).
void triangulate_pseudo_polygon(const Triangulation& tr, Index a, Index b, const Index* chain,
                                std::size_t n, std::vector<Index>& out) {
  if (n == 0) return;
  std::size_t ci = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const Index c = chain[ci], d = chain[i];
    if (geom::incircle_sos(tr.pt(a), tr.pt(b), tr.pt(c), tr.pt(d), a, b, c, d) == Sign::Positive) {
      ci = i;
    }
  }
  const Index c = chain[ci];
  out.push_back(a);
  out.push_back(b);
  out.push_back(c);
  triangulate_pseudo_polygon(tr, a, c, chain, ci, out);
  triangulate_pseudo_polygon(tr, c, b, chain + ci + 1, n - ci - 1, out);
}

std::uint64_t edge_key(Index x, Index y) {
  return (std::uint64_t(x) << 32) | y;
}

}  // namespace

void Triangulation::insert_segment(Index a0, Index b0, int segment_id, std::size_t& intersections) {
  std::vector<std::pair<Index, Index>> work{{a0, b0}};
  std::vector<Index> left, right, tris, fresh;
  std::unordered_map<std::uint64_t, Index> boundary, made;
  while (!work.empty()) {
    Index a = work.back().first;
    const Index b = work.back().second;
    work.pop_back();
    while (a != b) {
      // Mark an existing edge.
      const Index e = find_edge(a, b);
      if (e != kNone) {
        seg[e] = segment_id;
        seg[adj[e]] = segment_id;
        break;
      }
      // Find the triangle around a whose wedge holds the direction to b.
      const Index t0 = vtri[a];
      Index t = t0, start = kNone, collinear = kNone;
      for (std::size_t guard = 0; guard < num_slots() + 3; ++guard) {
        Index k = 0;
        while (tv[3 * t + k] != a) ++k;
        const Index u = tv[3 * t + next3(k)], w = tv[3 * t + prev3(k)];
        if (u != kGhost && w != kGhost) {
          const Sign su = orient(pt(a), pt(u), pt(b));
          const Sign sw = orient(pt(a), pt(w), pt(b));
          auto ahead = [&](Index x) {
            const double* pa = pt(a);
            return (pt(x)[0] - pa[0]) * (pt(b)[0] - pa[0]) +
                       (pt(x)[1] - pa[1]) * (pt(b)[1] - pa[1]) >
                   0;
          };
          if (su == Sign::Zero && ahead(u)) {
            collinear = u;
            break;
          }
          if (sw == Sign::Zero && ahead(w)) {
            collinear = w;
            break;
          }
          if (su == Sign::Positive && sw == Sign::Negative) {
            start = 3 * t + k;
            break;
          }
        }
        t = adj[3 * t + next3(k)] / 3;
        if (t == t0) break;
      }
      if (collinear != kNone) {
        // A vertex on the segment: constrain a-collinear, continue from there.
        const Index e2 = find_edge(a, collinear);
        seg[e2] = segment_id;
        seg[adj[e2]] = segment_id;
        a = collinear;
        continue;
      }
      if (start == kNone)
        throw Input2DError("triangulate: segment walk failed", ErrorKind::Internal);
      // Walk across the triangles the segment crosses.
      left.clear();
      right.clear();
      tris.clear();
      Index h = start;
      tris.push_back(h / 3);
      right.push_back(org(h));
      left.push_back(dst(h));
      Index end = kNone;
      bool restarted = false;
      for (;;) {
        if (seg[h] != kNoSegment) {
          // Crossing a constrained edge u->w: split it at the intersection, then insert the two
          // halves of a-b through the new vertex.
          const Index u = org(h), w = dst(h);
          const double* pa = pt(a);
          const double* pb = pt(b);
          const double ou = geom::orient2d_value(pa, pb, pt(u));
          const double ow = geom::orient2d_value(pa, pb, pt(w));
          double s = ou / (ou - ow);
          if (!(s > 0 && s < 1)) s = 0.5;
          const double x = pt(u)[0] + s * (pt(w)[0] - pt(u)[0]);
          const double y = pt(u)[1] + s * (pt(w)[1] - pt(u)[1]);
          Index v = kNone;
          for (const Index c : {a, b, u, w}) {
            if (pt(c)[0] == x && pt(c)[1] == y) v = c;
          }
          if (v == kNone) {
            v = add_vertex(x, y, VertexKind::Input);
            insert_on_edge(h, v);
            ++intersections;
          }
          if (v == a || v == b) throw Input2DError("triangulate: segments overlap");
          work.emplace_back(v, b);
          work.emplace_back(a, v);
          restarted = true;
          break;
        }
        const Index h2 = adj[h];
        const Index t2 = h2 / 3, j = h2 % 3;
        tris.push_back(t2);
        const Index v = tv[h2];
        if (v == b) {
          end = b;
          break;
        }
        const Sign o = orient(pt(a), pt(b), pt(v));
        if (o == Sign::Zero) {
          end = v;
          break;
        }
        if (o == Sign::Positive) {
          left.push_back(v);
          h = 3 * t2 + next3(j);
        } else {
          right.push_back(v);
          h = 3 * t2 + prev3(j);
        }
      }
      if (restarted) break;
      // Boundary of the crossed triangles, then the two pseudo-polygons.
      boundary.clear();
      made.clear();
      const int t_tag = tag[tris.front()];
      for (const Index ct : tris) tag[ct] = kDead;  // mark as cavity
      for (const Index ct : tris) {
        for (Index i = 0; i < 3; ++i) {
          const Index hh = 3 * ct + i;
          if (tag[adj[hh] / 3] == kDead) continue;
          boundary[edge_key(org(hh), dst(hh))] = hh;
        }
      }
      fresh.clear();
      triangulate_pseudo_polygon(*this, a, end, left.data(), left.size(), fresh);
      std::reverse(right.begin(), right.end());
      triangulate_pseudo_polygon(*this, end, a, right.data(), right.size(), fresh);
      // Resolve the outer neighbours before the slots are recycled.
      std::unordered_map<std::uint64_t, std::pair<Index, int>> outer;
      for (const auto& [key, hh] : boundary) outer[key] = {adj[hh], seg[hh]};
      for (const Index ct : tris) {
        tag[ct] = t_tag;
        free_triangle(ct);
      }
      for (std::size_t f = 0; f < fresh.size(); f += 3) {
        const Index nt = new_triangle(fresh[f], fresh[f + 1], fresh[f + 2], t_tag);
        for (Index i = 0; i < 3; ++i) {
          const Index hh = 3 * nt + i;
          const Index x = org(hh), y = dst(hh);
          const auto twin = made.find(edge_key(y, x));
          if (twin != made.end()) {
            link(hh, twin->second);
            made.erase(twin);
            continue;
          }
          const auto out = outer.find(edge_key(x, y));
          if (out != outer.end()) {
            link(hh, out->second.first);
            seg[hh] = out->second.second;
            continue;
          }
          made[edge_key(x, y)] = hh;
        }
      }
      if (!made.empty())
        throw Input2DError("triangulate: segment cavity not closed", ErrorKind::Internal);
      const Index ea = find_edge(a, end);
      if (ea == kNone)
        throw Input2DError("triangulate: segment insertion failed", ErrorKind::Internal);
      seg[ea] = segment_id;
      seg[adj[ea]] = segment_id;
      a = end;
    }
  }
}

std::string Triangulation::validate() const {
  for (Index t = 0; t < num_slots(); ++t) {
    if (!alive(t)) continue;
    for (Index i = 0; i < 3; ++i) {
      const Index h = 3 * t + i;
      const Index o = adj[h];
      if (o == kNone || !alive(o / 3)) return "dangling adjacency at " + std::to_string(h);
      if (adj[o] != h) return "asymmetric adjacency at " + std::to_string(h);
      if (org(o) != dst(h) || dst(o) != org(h)) return "edge mismatch at " + std::to_string(h);
      if ((seg[h] == kNoSegment) != (seg[o] == kNoSegment)) return "segment flag mismatch";
    }
    if (!ghost(t) &&
        orient(pt(tv[3 * t]), pt(tv[3 * t + 1]), pt(tv[3 * t + 2])) != Sign::Positive) {
      return "triangle " + std::to_string(t) + " not counterclockwise";
    }
  }
  return "";
}

}  // namespace delmesh::mesh2d::detail
