/// \file
/// Constrained Delaunay triangulation in the plane: Bowyer–Watson point insertion, Anglada's
/// segment insertion, flood-fill removal of the exterior and of holes. See
/// include/delmesh/surface/cdt2d.hpp for the local numbering and docs/cdt2d.md for the design.

#include "delmesh/surface/cdt2d.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "delmesh/geom/predicates.hpp"
#include "surface/cdt2d_impl.hpp"

namespace delmesh::surface {
namespace {

/// The vertex at infinity of ghost triangles (always local vertex 2 of a ghost).
constexpr std::uint32_t kInfinite = 0xFFFFFFFEu;

constexpr std::uint32_t next3(std::uint32_t i) {
  return i == 2 ? 0 : i + 1;
}
constexpr std::uint32_t prev3(std::uint32_t i) {
  return i == 0 ? 2 : i - 1;
}

/// Index of the cell of (x, y) along a Hilbert curve over a 2^16 x 2^16 grid (the classic
/// quadrant-rotation construction, Hilbert 1891; Butz 1971).
std::uint32_t hilbert_index(std::uint32_t x, std::uint32_t y) {
  std::uint32_t d = 0;
  for (std::uint32_t s = 1u << 15; s > 0; s >>= 1) {
    const std::uint32_t rx = (x & s) ? 1u : 0u;
    const std::uint32_t ry = (y & s) ? 1u : 0u;
    d += s * s * ((3u * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - (x & (s - 1)) + (x & ~(s - 1));
        y = s - 1 - (y & (s - 1)) + (y & ~(s - 1));
      }
      std::swap(x, y);
    }
  }
  return d;
}

/// The triangulation under construction: struct of arrays, local numbering of cdt2d.hpp.
class Triangulation {
 public:
  /// Start over on `points`: the state of a new object, with the arrays' memory kept (the
  /// surface layer triangulates thousands of small patches, one after the other).
  void reset(std::span<const double> points) {
    points_ = points;
    const std::size_t n = points.size() / 2;
    vertex_tri_.assign(n, kNoIndex);
    new_index_.assign(n + 1, kNoIndex);
    // A triangulation of n points has at most 2n - 2 triangles, ghosts included.
    const std::size_t expected = 2 * n + 8;
    tri_vertices_.clear();
    tri_adjacent_.clear();
    tri_segment_.clear();
    dead_.clear();
    stamp_.clear();
    free_.clear();
    outside_.clear();
    tri_vertices_.reserve(3 * expected);
    tri_adjacent_.reserve(3 * expected);
    dead_.reserve(expected);
    stamp_.reserve(expected);
    epoch_ = 0;
    last_ = 0;
    rng_ = kRngSeed;
  }

  // --- geometry -------------------------------------------------------------------------
  const double* point(std::uint32_t v) const { return points_.data() + 2 * std::size_t(v); }
  Sign orient(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
    return geom::orient2d(point(a), point(b), point(c));
  }
  Sign orient(std::uint32_t a, std::uint32_t b, const double* q) const {
    return geom::orient2d(point(a), point(b), q);
  }
  /// Is q, known to be collinear with a and b, strictly between them?
  bool strictly_between(std::uint32_t a, std::uint32_t b, const double* q) const {
    const double* pa = point(a);
    const double* pb = point(b);
    const int k = pa[0] != pb[0] ? 0 : 1;
    return (pa[k] < q[k] && q[k] < pb[k]) || (pb[k] < q[k] && q[k] < pa[k]);
  }
  /// Is q, known to be collinear with a and b, on the open ray from a through b?
  bool on_ray(std::uint32_t a, std::uint32_t b, std::uint32_t q) const {
    const double* pa = point(a);
    const double* pb = point(b);
    const double* pq = point(q);
    const int k = pa[0] != pb[0] ? 0 : 1;
    return pb[k] > pa[k] ? pq[k] > pa[k] : pq[k] < pa[k];
  }

  // --- access ---------------------------------------------------------------------------
  std::size_t num_slots() const { return tri_vertices_.size() / 3; }
  bool is_ghost(std::uint32_t t) const {
    return tri_vertices_[3 * std::size_t(t) + 2] == kInfinite;
  }
  bool is_dead(std::uint32_t t) const { return dead_[t] != 0; }
  std::uint32_t vertex(std::uint32_t t, std::uint32_t i) const { return tri_vertices_[3 * t + i]; }
  std::uint32_t local_index(std::uint32_t t, std::uint32_t v) const {
    const std::uint32_t* tv = &tri_vertices_[3 * std::size_t(t)];
    return tv[0] == v ? 0 : (tv[1] == v ? 1 : 2);
  }

  // --- construction -----------------------------------------------------------------------
  /// Start with the triangle (a,b,c), counterclockwise, and its three ghosts.
  void init(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    const std::uint32_t t = new_tri(a, b, c);
    const std::uint32_t g0 = new_tri(c, b, kInfinite);  // across edge 0 = (b,c)
    const std::uint32_t g1 = new_tri(a, c, kInfinite);  // across edge 1 = (c,a)
    const std::uint32_t g2 = new_tri(b, a, kInfinite);  // across edge 2 = (a,b)
    link(3 * t + 0, 3 * g0 + 2);
    link(3 * t + 1, 3 * g1 + 2);
    link(3 * t + 2, 3 * g2 + 2);
    // Ghost (x,y,inf): its edge 0 (y,inf) is edge 1 (inf,y) of the ghost that starts at y.
    link(3 * g0 + 0, 3 * g2 + 1);
    link(3 * g2 + 0, 3 * g1 + 1);
    link(3 * g1 + 0, 3 * g0 + 1);
    last_ = t;
  }

  /// Triangle containing q in its closure, or the ghost whose hull edge q is strictly outside
  /// of. Visibility walk from `start` with a randomised edge order (Devillers, Pion & Teillaud
  /// 2002, "Walking in a triangulation"), which terminates in any triangulation with
  /// probability 1. Returns kNoIndex after `max_steps` steps.
  std::uint32_t locate(const double* q, std::uint32_t start, std::size_t max_steps) {
    std::uint32_t t = start;
    for (std::size_t step = 0; step < max_steps; ++step) {
      if (is_ghost(t)) return t;
      rng_ ^= rng_ << 13;
      rng_ ^= rng_ >> 17;
      rng_ ^= rng_ << 5;
      const std::uint32_t r = rng_ % 3;
      bool moved = false;
      for (std::uint32_t k = 0; k < 3; ++k) {
        const std::uint32_t e = (r + k) % 3;
        const std::uint32_t a = tri_vertices_[3 * t + next3(e)];
        const std::uint32_t b = tri_vertices_[3 * t + prev3(e)];
        if (orient(a, b, q) == Sign::Negative) {
          t = tri_adjacent_[3 * t + e] / 3;
          moved = true;
          break;
        }
      }
      if (!moved) return t;
    }
    return kNoIndex;
  }

  /// Does the circumcircle of t (for a ghost: its open outer half-plane plus its open hull
  /// edge) contain vertex p?
  bool in_conflict(std::uint32_t t, std::uint32_t p) const {
    const std::uint32_t* tv = &tri_vertices_[3 * std::size_t(t)];
    if (tv[2] == kInfinite) {
      const Sign s = orient(tv[0], tv[1], p);
      if (s != Sign::Zero) return s == Sign::Positive;
      return strictly_between(tv[0], tv[1], point(p));
    }
    return geom::incircle_sos(point(tv[0]), point(tv[1]), point(tv[2]), point(p), tv[0], tv[1],
                              tv[2], p) == Sign::Positive;
  }

  /// Bowyer–Watson insertion of vertex p. Returns the vertex p coincides with, or kNoIndex.
  std::uint32_t insert_vertex(std::uint32_t p) {
    const double* q = point(p);
    std::uint32_t t = locate(q, last_, std::size_t(-1));
    if (!is_ghost(t)) {
      for (std::uint32_t i = 0; i < 3; ++i) {
        const double* v = point(tri_vertices_[3 * t + i]);
        if (v[0] == q[0] && v[1] == q[1]) return tri_vertices_[3 * t + i];
      }
    }
    // Dig the cavity: breadth-first over triangles in conflict with p.
    epoch_ += 2;
    const std::uint32_t in = epoch_;
    const std::uint32_t out = epoch_ + 1;
    cavity_.clear();
    boundary_.clear();
    cavity_.push_back(t);
    stamp_[t] = in;
    for (std::size_t k = 0; k < cavity_.size(); ++k) {
      const std::uint32_t c = cavity_[k];
      for (std::uint32_t e = 0; e < 3; ++e) {
        const std::uint32_t adj = tri_adjacent_[3 * c + e];
        const std::uint32_t n = adj / 3;
        if (stamp_[n] != in && stamp_[n] != out) {
          if (in_conflict(n, p)) {
            stamp_[n] = in;
            cavity_.push_back(n);
            continue;
          }
          stamp_[n] = out;
        }
        if (stamp_[n] == out) boundary_.push_back(3 * c + e);
      }
    }
    // Star the cavity boundary from p, reusing the cavity's slots.
    // Read every boundary edge before any cavity slot is overwritten.
    edges_.clear();
    for (const std::uint32_t slot : boundary_) {
      const std::uint32_t c = slot / 3;
      const std::uint32_t e = slot % 3;
      edges_.push_back(
          {tri_vertices_[3 * c + next3(e)], tri_vertices_[3 * c + prev3(e)], tri_adjacent_[slot]});
    }
    fresh_.clear();
    for (std::size_t k = 0; k < edges_.size(); ++k) {
      const std::uint32_t u = edges_[k].u;
      const std::uint32_t w = edges_[k].w;
      const std::uint32_t outer = edges_[k].outer;
      Fresh f;
      if (u == kInfinite) {
        f.tri = k < cavity_.size() ? reuse(cavity_[k], w, p, u) : new_tri(w, p, u);
        f.lu = 2, f.lw = 0, f.lp = 1;
      } else if (w == kInfinite) {
        f.tri = k < cavity_.size() ? reuse(cavity_[k], p, u, w) : new_tri(p, u, w);
        f.lu = 1, f.lw = 2, f.lp = 0;
      } else {
        f.tri = k < cavity_.size() ? reuse(cavity_[k], u, w, p) : new_tri(u, w, p);
        f.lu = 0, f.lw = 1, f.lp = 2;
        last_ = f.tri;
      }
      f.w = w;
      link(3 * f.tri + f.lp, outer);
      new_index_[u == kInfinite ? new_index_.size() - 1 : u] = std::uint32_t(fresh_.size());
      fresh_.push_back(f);
    }
    for (std::size_t k = boundary_.size(); k < cavity_.size(); ++k) kill(cavity_[k]);
    // Edge (w,p) of the triangle on boundary edge (u,w) is edge (p,w) of the one starting at w.
    for (const Fresh& f : fresh_) {
      const Fresh& g = fresh_[new_index_[f.w == kInfinite ? new_index_.size() - 1 : f.w]];
      link(3 * f.tri + f.lu, 3 * g.tri + g.lw);
    }
    return kNoIndex;
  }

  // --- constraints -------------------------------------------------------------------------
  void start_constraints() { tri_segment_.assign(tri_vertices_.size(), kNoIndex); }

  /// Insert segment (a,b) with id `sid`; returns the number of vertices it was split at.
  std::size_t insert_segment(std::uint32_t a, std::uint32_t b, std::uint32_t sid) {
    std::size_t splits = 0;
    while (a != b) {
      const std::uint32_t end = insert_subsegment(a, b, sid);
      if (end != b) ++splits;
      a = end;
    }
    return splits;
  }

  /// Insert the part of segment (a,b) from a to the first vertex on it; returns that vertex.
  std::uint32_t insert_subsegment(std::uint32_t a, std::uint32_t b, std::uint32_t sid) {
    // Find the triangle (a,x,y) of a's star whose wedge contains the direction a->b.
    const std::uint32_t t0 = vertex_tri_[a];
    std::uint32_t t = t0;
    std::uint32_t x = kNoIndex, y = kNoIndex;
    for (std::size_t guard = 0;; ++guard) {
      if (guard > num_slots()) throw internal("vertex star walk did not close");
      const std::uint32_t i = local_index(t, a);
      if (!is_ghost(t)) {
        x = tri_vertices_[3 * t + next3(i)];
        y = tri_vertices_[3 * t + prev3(i)];
        if (x == b) {
          mark(3 * t + prev3(i), sid);
          return b;
        }
        if (y == b) {
          mark(3 * t + next3(i), sid);
          return b;
        }
        const Sign sx = orient(a, b, x);
        const Sign sy = orient(a, b, y);
        if (sx == Sign::Zero && on_ray(a, b, x)) {
          mark(3 * t + prev3(i), sid);
          return x;
        }
        if (sy == Sign::Zero && on_ray(a, b, y)) {
          mark(3 * t + next3(i), sid);
          return y;
        }
        if (sx == Sign::Negative && sy == Sign::Positive) break;
      }
      t = tri_adjacent_[3 * t + next3(i)] / 3;
      if (t == t0) throw internal("no triangle around a vertex contains the segment direction");
    }
    // Walk across the triangles the open segment crosses, collecting both chains.
    left_.clear();
    right_.clear();
    crossed_.clear();
    right_.push_back(x);
    left_.push_back(y);
    crossed_.push_back(t);
    std::uint32_t slot = 3 * t + local_index(t, a);
    std::uint32_t end = kNoIndex;
    for (;;) {
      if (tri_segment_[slot] != kNoIndex) {
        throw Cdt2dError(Cdt2dErrorKind::IntersectingSegments,
                         "segments " + std::to_string(std::min(sid, tri_segment_[slot])) + " and " +
                             std::to_string(std::max(sid, tri_segment_[slot])) + " intersect",
                         std::min(sid, tri_segment_[slot]), std::max(sid, tri_segment_[slot]));
      }
      const std::uint32_t adj = tri_adjacent_[slot];
      const std::uint32_t t2 = adj / 3;
      if (is_ghost(t2)) throw internal("segment walk left the convex hull");
      crossed_.push_back(t2);
      const std::uint32_t z = tri_vertices_[adj];
      if (z == b) {
        end = b;
        break;
      }
      const Sign sz = orient(a, b, z);
      if (sz == Sign::Zero) {
        end = z;
        break;
      }
      if (sz == Sign::Positive) {
        slot = 3 * t2 + local_index(t2, y);
        y = z;
        left_.push_back(z);
      } else {
        slot = 3 * t2 + local_index(t2, x);
        x = z;
        right_.push_back(z);
      }
    }
    // Retriangulate: the left polygon is (a, end, left chain from end back to a), the right one
    // (end, a, right chain from a to end), both counterclockwise.
    std::reverse(left_.begin(), left_.end());
    made_.clear();
    triangulate_pseudo_polygon(a, end, left_);
    triangulate_pseudo_polygon(end, a, right_);
    replace_region();
    // Mark the new edge (a,end): it is the edge opposite the third vertex of a triangle of a.
    for (std::uint32_t m : made_) {
      const std::uint32_t* tv = &tri_vertices_[3 * std::size_t(m)];
      for (std::uint32_t i = 0; i < 3; ++i) {
        if (tv[next3(i)] == a && tv[prev3(i)] == end) {
          mark(3 * m + i, sid);
          return end;
        }
      }
    }
    throw internal("inserted segment edge not found");
  }

  /// Triangulate the pseudo-polygon (u, w, chain...) (counterclockwise, chain listed from w to
  /// u, all chain vertices left of u->w): pick the chain vertex c whose circle through u,w is
  /// empty of the other chain vertices, emit (u,w,c), recurse on both sides (Anglada 1997).
  /// Explicit stack; triangles go to pending_ (3 vertices each).
  void triangulate_pseudo_polygon(std::uint32_t u, std::uint32_t w,
                                  const std::vector<std::uint32_t>& chain) {
    jobs_.clear();
    jobs_.push_back({u, w, 0, std::uint32_t(chain.size())});
    while (!jobs_.empty()) {
      const Job j = jobs_.back();
      jobs_.pop_back();
      if (j.lo >= j.hi) continue;
      std::uint32_t m = j.lo;
      for (std::uint32_t k = j.lo + 1; k < j.hi; ++k) {
        const std::uint32_t c = chain[m];
        const std::uint32_t d = chain[k];
        if (geom::incircle_sos(point(j.u), point(j.w), point(c), point(d), j.u, j.w, c, d) ==
            Sign::Positive) {
          m = k;
        }
      }
      const std::uint32_t c = chain[m];
      pending_.push_back(j.u);
      pending_.push_back(j.w);
      pending_.push_back(c);
      jobs_.push_back({c, j.w, j.lo, m});
      jobs_.push_back({j.u, c, m + 1, j.hi});
    }
  }

  /// Replace the triangles in crossed_ by those in pending_, relinking by matching directed
  /// edges: a new edge (u,w) either was a boundary edge of the removed region (same direction)
  /// or meets its twin (w,u) among the new triangles.
  void replace_region() {
    epoch_ += 2;
    for (std::uint32_t c : crossed_) stamp_[c] = epoch_;
    region_edges_.clear();
    for (std::uint32_t c : crossed_) {
      for (std::uint32_t e = 0; e < 3; ++e) {
        const std::uint32_t adj = tri_adjacent_[3 * c + e];
        if (stamp_[adj / 3] == epoch_) continue;
        const std::uint64_t key = (std::uint64_t(tri_vertices_[3 * c + next3(e)]) << 32) |
                                  tri_vertices_[3 * c + prev3(e)];
        region_edges_.push_back({key, adj, tri_segment_[3 * c + e]});
      }
    }
    std::sort(region_edges_.begin(), region_edges_.end(),
              [](const EdgeRec& p, const EdgeRec& q) { return p.key < q.key; });
    const std::size_t count = pending_.size() / 3;
    new_edges_.clear();
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t* v = &pending_[3 * k];
      const std::uint32_t tri =
          k < crossed_.size() ? reuse(crossed_[k], v[0], v[1], v[2]) : new_tri(v[0], v[1], v[2]);
      made_.push_back(tri);
      last_ = tri;
      for (std::uint32_t e = 0; e < 3; ++e) {
        const std::uint64_t key = (std::uint64_t(v[next3(e)]) << 32) | v[prev3(e)];
        new_edges_.push_back({key, 3 * tri + e, kNoIndex});
      }
    }
    for (std::size_t k = count; k < crossed_.size(); ++k) kill(crossed_[k]);
    pending_.clear();
    std::sort(new_edges_.begin(), new_edges_.end(),
              [](const EdgeRec& p, const EdgeRec& q) { return p.key < q.key; });
    auto find = [](const std::vector<EdgeRec>& recs, std::uint64_t key) -> const EdgeRec* {
      auto it = std::lower_bound(recs.begin(), recs.end(), key,
                                 [](const EdgeRec& r, std::uint64_t k) { return r.key < k; });
      return it != recs.end() && it->key == key ? &*it : nullptr;
    };
    for (const EdgeRec& r : new_edges_) {
      if (const EdgeRec* b = find(region_edges_, r.key)) {
        link(r.slot, b->slot);
        tri_segment_[r.slot] = b->segment;
        continue;
      }
      const std::uint64_t twin = (r.key << 32) | (r.key >> 32);
      const EdgeRec* o = find(new_edges_, twin);
      if (o == nullptr) throw internal("pseudo-polygon retriangulation left an edge unmatched");
      tri_adjacent_[r.slot] = o->slot;
      tri_segment_[r.slot] = kNoIndex;
    }
  }

  // --- domain -----------------------------------------------------------------------------
  /// Flood-fill from `seeds` without crossing segments; marks reached triangles in outside_.
  void flood_outside(std::vector<std::uint32_t>& stack) {
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      for (std::uint32_t e = 0; e < 3; ++e) {
        if (tri_segment_[3 * t + e] != kNoIndex) continue;
        const std::uint32_t n = tri_adjacent_[3 * t + e] / 3;
        if (outside_[n]) continue;
        outside_[n] = 1;
        stack.push_back(n);
      }
    }
  }

  /// Fills the triangles, adjacency and edge segments of `result` (cleared first).
  void finish(std::span<const double> holes, const Cdt2dOptions& options, Cdt2dResult& result) {
    const std::size_t slots = num_slots();
    outside_.assign(slots, 0);
    std::vector<std::uint32_t>& stack = finish_stack_;
    stack.clear();
    for (std::uint32_t t = 0; t < slots; ++t) {
      if (dead_[t] || !is_ghost(t)) continue;
      outside_[t] = 1;
      if (!options.keep_convex_hull) stack.push_back(t);
    }
    flood_outside(stack);
    for (std::uint32_t t = 0; t < slots; ++t) {
      if (!dead_[t] && !is_ghost(t)) {
        last_ = t;
        break;
      }
    }
    for (std::size_t h = 0; 2 * h + 1 < holes.size(); ++h) {
      const double* q = &holes[2 * h];
      std::uint32_t t = locate(q, last_, 4 * slots + 64);
      if (t == kNoIndex) t = locate_by_scan(q);
      if (t == kNoIndex || is_ghost(t) || outside_[t]) continue;
      outside_[t] = 1;
      stack.push_back(t);
      flood_outside(stack);
    }
    result.triangles.clear();
    result.adjacency.clear();
    result.edge_segment.clear();
    std::vector<std::uint32_t>& renumber = renumber_;
    renumber.assign(slots, kNoIndex);
    std::uint32_t kept = 0;
    for (std::uint32_t t = 0; t < slots; ++t) {
      if (dead_[t] || outside_[t]) continue;
      renumber[t] = kept++;
      result.triangles.insert(result.triangles.end(), &tri_vertices_[3 * t],
                              &tri_vertices_[3 * t] + 3);
    }
    if (options.want_adjacency) {
      result.adjacency.resize(3 * std::size_t(kept));
      result.edge_segment.resize(3 * std::size_t(kept));
      for (std::uint32_t t = 0; t < slots; ++t) {
        if (renumber[t] == kNoIndex) continue;
        for (std::uint32_t e = 0; e < 3; ++e) {
          const std::uint32_t adj = tri_adjacent_[3 * t + e];
          const std::uint32_t r = renumber[adj / 3];
          result.adjacency[3 * renumber[t] + e] = r == kNoIndex ? kNoIndex : 3 * r + adj % 3;
          result.edge_segment[3 * renumber[t] + e] = tri_segment_[3 * t + e];
        }
      }
    }
  }

  std::uint32_t locate_by_scan(const double* q) const {
    for (std::uint32_t t = 0; t < num_slots(); ++t) {
      if (dead_[t] || is_ghost(t)) continue;
      const std::uint32_t* tv = &tri_vertices_[3 * std::size_t(t)];
      if (orient(tv[0], tv[1], q) != Sign::Negative && orient(tv[1], tv[2], q) != Sign::Negative &&
          orient(tv[2], tv[0], q) != Sign::Negative) {
        return t;
      }
    }
    return kNoIndex;
  }

  static Cdt2dError internal(const char* what) {
    return Cdt2dError(Cdt2dErrorKind::Internal, std::string("cdt2d internal error: ") + what);
  }

 private:
  struct Fresh {
    std::uint32_t tri, w, lu, lw, lp;
  };
  struct BoundaryEdge {
    std::uint32_t u, w, outer;
  };
  struct EdgeRec {
    std::uint64_t key;
    std::uint32_t slot;
    std::uint32_t segment;
  };

  void link(std::uint32_t s, std::uint32_t r) {
    tri_adjacent_[s] = r;
    tri_adjacent_[r] = s;
  }
  void mark(std::uint32_t slot, std::uint32_t sid) {
    if (tri_segment_[slot] != kNoIndex) return;
    tri_segment_[slot] = sid;
    tri_segment_[tri_adjacent_[slot]] = sid;
  }
  void touch(std::uint32_t t) {
    const std::uint32_t* tv = &tri_vertices_[3 * std::size_t(t)];
    if (tv[2] == kInfinite) return;
    vertex_tri_[tv[0]] = t;
    vertex_tri_[tv[1]] = t;
    vertex_tri_[tv[2]] = t;
  }
  std::uint32_t new_tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    std::uint32_t t;
    if (!free_.empty()) {
      t = free_.back();
      free_.pop_back();
      dead_[t] = 0;
    } else {
      t = std::uint32_t(num_slots());
      tri_vertices_.resize(tri_vertices_.size() + 3);
      tri_adjacent_.resize(tri_adjacent_.size() + 3, kNoIndex);
      if (!tri_segment_.empty()) tri_segment_.resize(tri_segment_.size() + 3, kNoIndex);
      dead_.push_back(0);
      stamp_.push_back(0);
    }
    return reuse(t, a, b, c);
  }
  std::uint32_t reuse(std::uint32_t t, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    tri_vertices_[3 * t + 0] = a;
    tri_vertices_[3 * t + 1] = b;
    tri_vertices_[3 * t + 2] = c;
    touch(t);
    return t;
  }
  void kill(std::uint32_t t) {
    dead_[t] = 1;
    free_.push_back(t);
  }

  std::span<const double> points_;
  std::vector<std::uint32_t> tri_vertices_;
  std::vector<std::uint32_t> tri_adjacent_;
  std::vector<std::uint32_t> tri_segment_;
  std::vector<std::uint8_t> dead_;
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint32_t> free_;
  std::vector<std::uint32_t> vertex_tri_;
  std::vector<std::uint8_t> outside_;
  std::uint32_t epoch_ = 0;
  std::uint32_t last_ = 0;
  static constexpr std::uint32_t kRngSeed = 2463534242u;
  std::uint32_t rng_ = kRngSeed;
  // Scratch of insert_vertex.
  std::vector<std::uint32_t> cavity_, boundary_, new_index_;
  std::vector<Fresh> fresh_;
  std::vector<BoundaryEdge> edges_;
  // Scratch of insert_subsegment.
  std::vector<std::uint32_t> left_, right_, crossed_, pending_, made_;
  std::vector<EdgeRec> region_edges_, new_edges_;
  struct Job {
    std::uint32_t u, w, lo, hi;
  };
  std::vector<Job> jobs_;
  // Scratch of finish.
  std::vector<std::uint32_t> finish_stack_, renumber_;
};

}  // namespace

void cdt2d_into(std::span<const double> points, std::span<const std::uint32_t> segments,
                std::span<const double> holes, const Cdt2dOptions& options, Cdt2dResult& result) {
  if (points.size() % 2 != 0 || segments.size() % 2 != 0 || holes.size() % 2 != 0) {
    throw Cdt2dError(Cdt2dErrorKind::InvalidInput,
                     "cdt2d: points, segments and holes must have an even number of entries");
  }
  const std::size_t n = points.size() / 2;
  if (n >= std::size_t(kInfinite)) {
    throw Cdt2dError(Cdt2dErrorKind::InvalidInput, "cdt2d: too many points for 32-bit indices");
  }
  // The predicates are exact only within their coordinate range (geom/predicates.hpp).
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!geom::coordinate_in_range(points[i])) {
      throw Cdt2dError(Cdt2dErrorKind::InvalidInput,
                       "cdt2d: point " + std::to_string(i / 2) +
                           " has a coordinate that is not finite or outside the exact range of "
                           "the predicates");
    }
  }
  for (std::size_t i = 0; i < holes.size(); ++i) {
    if (!geom::coordinate_in_range(holes[i])) {
      throw Cdt2dError(Cdt2dErrorKind::InvalidInput,
                       "cdt2d: hole " + std::to_string(i / 2) +
                           " has a coordinate that is not finite or outside the exact range");
    }
  }
  for (std::size_t s = 0; s < segments.size(); ++s) {
    if (segments[s] >= n) {
      throw Cdt2dError(Cdt2dErrorKind::InvalidInput,
                       "cdt2d: segment " + std::to_string(s / 2) + " refers to point " +
                           std::to_string(segments[s]) + " of " + std::to_string(n),
                       std::uint32_t(s / 2));
    }
  }

  result.triangles.clear();
  result.adjacency.clear();
  result.edge_segment.clear();
  result.num_duplicates = 0;
  result.degenerate_segments.clear();
  result.num_split_segments = 0;
  result.collinear = false;
  result.representative.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.representative[i] = std::uint32_t(i);

  // Hilbert order; equal points get equal keys and stay in index order, so the first copy of a
  // duplicated point is the one inserted.
  thread_local std::vector<std::uint64_t> order;
  order.resize(n);
  {
    double lo[2] = {0, 0}, hi[2] = {0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 2; ++k) {
        const double v = points[2 * i + k];
        if (i == 0 || v < lo[k]) lo[k] = v;
        if (i == 0 || v > hi[k]) hi[k] = v;
      }
    }
    double scale[2];
    for (int k = 0; k < 2; ++k) {
      // Halve before subtracting so extents near the double range cannot overflow.
      const double half_extent = hi[k] / 2 - lo[k] / 2;
      scale[k] = half_extent > 0 ? 32767.0 / half_extent : 0.0;
    }
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t q[2];
      for (int k = 0; k < 2; ++k) {
        const double v = (points[2 * i + k] / 2 - lo[k] / 2) * scale[k];
        q[k] = std::uint32_t(std::clamp(v, 0.0, 65535.0));
      }
      order[i] = (std::uint64_t(hilbert_index(q[0], q[1])) << 32) | i;
    }
    std::sort(order.begin(), order.end());
  }

  thread_local Triangulation tri;
  tri.reset(points);
  // First triangle: the first point, the first point distinct from it, the first point not
  // collinear with both, in Hilbert order.
  std::uint32_t a = kNoIndex, b = kNoIndex, c = kNoIndex;
  if (n > 0) a = std::uint32_t(order[0]);
  for (std::size_t k = 1; k < n && b == kNoIndex; ++k) {
    const std::uint32_t v = std::uint32_t(order[k]);
    if (points[2 * v] != points[2 * a] || points[2 * v + 1] != points[2 * a + 1]) b = v;
  }
  Sign abc = Sign::Zero;
  for (std::size_t k = 1; k < n && b != kNoIndex && c == kNoIndex; ++k) {
    const std::uint32_t v = std::uint32_t(order[k]);
    abc = tri.orient(a, b, v);
    if (abc != Sign::Zero) c = v;
  }
  if (c == kNoIndex) {
    // Collinear (or fewer than three distinct points): no triangles; merge duplicates only.
    result.collinear = true;
    std::vector<std::uint32_t> by_coord(n);
    for (std::size_t i = 0; i < n; ++i) by_coord[i] = std::uint32_t(i);
    std::sort(by_coord.begin(), by_coord.end(), [&](std::uint32_t p, std::uint32_t q) {
      if (points[2 * p] != points[2 * q]) return points[2 * p] < points[2 * q];
      if (points[2 * p + 1] != points[2 * q + 1]) return points[2 * p + 1] < points[2 * q + 1];
      return p < q;
    });
    for (std::size_t k = 1; k < n; ++k) {
      const std::uint32_t p = by_coord[k - 1], q = by_coord[k];
      if (points[2 * p] == points[2 * q] && points[2 * p + 1] == points[2 * q + 1]) {
        result.representative[q] = result.representative[p];
        ++result.num_duplicates;
      }
    }
    return;
  }
  if (abc == Sign::Positive) {
    tri.init(a, b, c);
  } else {
    tri.init(a, c, b);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t v = std::uint32_t(order[k]);
    if (v == a || v == b || v == c) continue;
    const std::uint32_t same = tri.insert_vertex(v);
    if (same != kNoIndex) {
      result.representative[v] = same;
      ++result.num_duplicates;
    }
  }

  tri.start_constraints();
  for (std::size_t s = 0; 2 * s < segments.size(); ++s) {
    const std::uint32_t sa = result.representative[segments[2 * s]];
    const std::uint32_t sb = result.representative[segments[2 * s + 1]];
    if (sa == sb) {
      result.degenerate_segments.push_back(std::uint32_t(s));
      continue;
    }
    if (tri.insert_segment(sa, sb, std::uint32_t(s)) > 0) ++result.num_split_segments;
  }

  tri.finish(holes, options, result);
}

Cdt2dResult cdt2d(std::span<const double> points, std::span<const std::uint32_t> segments,
                  std::span<const double> holes, const Cdt2dOptions& options) {
  Cdt2dResult result;
  cdt2d_into(points, segments, holes, options, result);
  return result;
}

}  // namespace delmesh::surface
