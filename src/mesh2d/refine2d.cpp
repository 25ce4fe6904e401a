/// Ruppert/Chew/Shewchuk refinement with off-centres (refine2d.hpp).

#include "mesh2d/refine2d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

namespace delmesh::mesh2d::detail {

using delmesh::Sign;

double sq(double x) {
  return x * x;
}

namespace {

struct BadTriangle {
  double key;  ///< sin^2 of the smallest angle (smaller first)
  Index t, a, b, c;
  bool operator<(const BadTriangle& o) const { return key > o.key; }
};

struct SegmentSplit {
  Index u, v;
  bool forced;  ///< split even if no longer encroached (a point was rejected because of it)
};

class Refiner {
 public:
  Refiner(Triangulation& tr, RefineSetup& setup, Report2D& report)
      : tr_(tr), s_(setup), opt_(*setup.options), report_(report) {
    quality_ = opt_.quality && opt_.min_angle_degrees > 0;
    const double theta = opt_.min_angle_degrees * M_PI / 180.0;
    sin2_ = quality_ ? sq(std::sin(theta)) : 0;
    const double c = std::cos(theta);
    lens_ = sq(2 * c * c - 1);
    off_ = 0.475 * std::sqrt((1 + c) / (1 - c));
    budget_ = opt_.max_steiner ? opt_.max_steiner : 50 * tr.num_vertices() + 10000000;
  }

  void run() {
    // Every subsegment, then every domain triangle.
    for (Index t = 0; t < tr_.num_slots(); ++t) {
      if (!tr_.alive(t)) continue;
      for (Index i = 0; i < 3; ++i) {
        const Index h = 3 * t + i;
        if (tr_.seg[h] != kNoSegment && encroached(h)) {
          enc_.push_back({tr_.org(h), tr_.dst(h), false});
        }
      }
    }
    for (Index t = 0; t < tr_.num_slots(); ++t) {
      if (tr_.alive(t)) test_triangle(t);
    }
    split_encroached();
    while (!bad_.empty() && steiner_ < budget_) {
      const BadTriangle b = bad_.top();
      bad_.pop();
      if (!still(b)) continue;
      split_triangle(b);
      if (debug_) {
        const std::string problem = tr_.validate();
        if (!problem.empty()) throw std::logic_error("refine2d: " + problem);
      }
      if (!enc_.empty()) {
        // The point was withdrawn for the subsegments it encroaches: split them, then retry
        // the triangle if it survived. Without a split (too short to split) it is given up,
        // so every pass of this loop inserts a vertex or drops a triangle.
        const std::size_t before = steiner_;
        split_encroached();
        if (steiner_ > before && still(b)) bad_.push(b);
      }
    }
    report_.steiner_points += steiner_;
  }

  bool budget_exhausted() const { return steiner_ >= budget_; }

 private:
  bool domain(Index t) const { return tr_.tag[t] >= 0; }

  bool still(const BadTriangle& b) const {
    return tr_.alive(b.t) && tr_.tv[3 * b.t] == b.a && tr_.tv[3 * b.t + 1] == b.b &&
           tr_.tv[3 * b.t + 2] == b.c;
  }

  /// Does the apex of h's triangle encroach the subsegment h?
  bool encroached(Index h) const {
    const Index t = h / 3;
    if (tr_.ghost(t)) return false;
    if (!domain(t) && !opt_.conforming_delaunay) return false;
    const double* a = tr_.pt(tr_.org(h));
    const double* b = tr_.pt(tr_.dst(h));
    const double* p = tr_.pt(tr_.apex(h));
    return encroaches(a, b, p);
  }

  bool encroaches(const double* a, const double* b, const double* p) const {
    const double ax = a[0] - p[0], ay = a[1] - p[1];
    const double bx = b[0] - p[0], by = b[1] - p[1];
    const double dot = ax * bx + ay * by;
    if (!(dot < 0)) return false;
    if (opt_.conforming_delaunay || !quality_) return true;
    // Diametral lens: the apex sees the segment at more than 180 - 2 theta degrees.
    return dot * dot >= lens_ * (ax * ax + ay * ay) * (bx * bx + by * by);
  }

  double size_at(Index v) const { return v < s_.vertex_size.size() ? s_.vertex_size[v] : 0; }

  void test_triangle(Index t) {
    if (!domain(t) || tr_.ghost(t)) return;
    const Index v0 = tr_.tv[3 * t], v1 = tr_.tv[3 * t + 1], v2 = tr_.tv[3 * t + 2];
    const double* p0 = tr_.pt(v0);
    const double* p1 = tr_.pt(v1);
    const double* p2 = tr_.pt(v2);
    const double l0 = sq(p1[0] - p2[0]) + sq(p1[1] - p2[1]);
    const double l1 = sq(p2[0] - p0[0]) + sq(p2[1] - p0[1]);
    const double l2 = sq(p0[0] - p1[0]) + sq(p0[1] - p1[1]);
    const double area2 = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
    const double shortest = std::min({l0, l1, l2});
    const double longest = std::max({l0, l1, l2});
    const double key = area2 * area2 * shortest / (l0 * l1 * l2);
    bool bad = false;
    const double area = 0.5 * area2;
    if (opt_.max_area > 0 && area > opt_.max_area) bad = true;
    const int tg = tr_.tag[t];
    if (tg < static_cast<int>(s_.region_max_area.size()) && s_.region_max_area[tg] > 0 &&
        area > s_.region_max_area[tg]) {
      bad = true;
    }
    if (!s_.vertex_size.empty()) {
      double sum = 0;
      int n = 0;
      for (const Index v : {v0, v1, v2}) {
        const double h = size_at(v);
        if (h > 0) sum += h, ++n;
      }
      if (n > 0 && longest > sq(sum / n)) bad = true;
    }
    if (opt_.size) {
      const double h = opt_.size((p0[0] + p1[0] + p2[0]) / 3, (p0[1] + p1[1] + p2[1]) / 3);
      if (h > 0 && longest > h * h) bad = true;
    }
    if (!bad && quality_ && key < sin2_) {
      if (!in_small_input_angle(tr_, s_, t)) bad = true;
    }
    if (bad) bad_.push({key, t, v0, v1, v2});
  }

  void split_encroached() {
    while (!enc_.empty()) {
      const SegmentSplit s = enc_.front();
      enc_.pop_front();
      const Index h = tr_.find_edge(s.u, s.v);
      if (h == kNone || tr_.seg[h] == kNoSegment) continue;
      if (!s.forced && !encroached(h) && !encroached(tr_.adj[h])) continue;
      split_segment(h);
    }
  }

  void split_segment(Index h) {
    const Index u = tr_.org(h), v = tr_.dst(h);
    const double* pu = tr_.pt(u);
    const double* pv = tr_.pt(v);
    const double len = std::hypot(pv[0] - pu[0], pv[1] - pu[1]);
    if (len < 2 * s_.min_length) return;
    if (steiner_ >= budget_) return;
    const bool ju = u < s_.joint.size() && s_.joint[u] != 0;
    const bool jv = v < s_.joint.size() && s_.joint[v] != 0;
    double split = 0.5;
    if (ju != jv) {
      // Concentric shells: the new vertex at a power-of-two distance from the joint.
      double p2 = 1;
      while (len > 3 * p2) p2 *= 2;
      while (len < 1.5 * p2) p2 *= 0.5;
      split = p2 / len;
      if (jv) split = 1 - split;
    }
    // The split point is rounded, so it may lie off the segment's line: it must still see both
    // apexes on the correct side, or the new triangles would be inverted. Where an apex lies
    // within rounding of the line, other parameters round differently; after those the split
    // is refused (the caller then drops what asked for it, reported as a precision limit).
    double x = 0, y = 0;
    bool placed = false;
    const double tries[] = {split, 0.5, 0.45, 0.55, 0.4, 0.6, 0.35, 0.65, 0.3, 0.7};
    // Points are placed on the input segment's own line, from its exact endpoints, so that
    // rounding errors do not accumulate along chains of subsegments.
    const int sg0 = tr_.seg[h];
    const double* pa = pu;
    const double* pb = pv;
    double tu = 0, tv = 1;
    if (sg0 >= 0 && 2 * std::size_t(sg0) + 1 < s_.segment_ends.size() &&
        s_.segment_ends[2 * sg0] != kNone) {
      pa = tr_.pt(s_.segment_ends[2 * sg0]);
      pb = tr_.pt(s_.segment_ends[2 * sg0 + 1]);
      const double dx = pb[0] - pa[0], dy = pb[1] - pa[1];
      const double l2 = dx * dx + dy * dy;
      tu = ((pu[0] - pa[0]) * dx + (pu[1] - pa[1]) * dy) / l2;
      tv = ((pv[0] - pa[0]) * dx + (pv[1] - pa[1]) * dy) / l2;
    }
    for (const double t : tries) {
      const double tt = tu + t * (tv - tu);
      x = pa[0] + tt * (pb[0] - pa[0]);
      y = pa[1] + tt * (pb[1] - pa[1]);
      if (tt <= 0 || tt >= 1) continue;
      if (fits_on_edge(h, x, y)) {
        placed = true;
        split = t;
        break;
      }
    }
    if (!placed) return;
    const int sg = tr_.seg[h];
    const Index m = tr_.add_vertex(x, y, VertexKind::Segment, static_cast<Index>(sg));
    if (!s_.vertex_size.empty()) {
      s_.vertex_size.push_back((1 - split) * size_at(u) + split * size_at(v));
    }
    tr_.insert_on_edge(h, m);
    if (debug_) {
      const std::string problem = tr_.validate();
      if (!problem.empty()) {
        char buf[400];
        std::snprintf(buf, sizeof buf, " u=(%.17g,%.17g) v=(%.17g,%.17g) m=(%.17g,%.17g) split=%g",
                      pu[0], pu[1], pv[0], pv[1], x, y, split);
        throw std::logic_error("refine2d: segment split: " + problem + buf);
      }
    }
    ++steiner_;
    ++report_.steiner_on_segments;
    after_insertion(m, true);
  }

  /// Would (x, y) split half-edge h (u->w, apexes a and b) into four counterclockwise triangles?
  bool fits_on_edge(Index h, double x, double y) const {
    const double m[2] = {x, y};
    for (const Index e : {h, tr_.adj[h]}) {
      const Index apex = tr_.apex(e);
      if (apex == kGhost) continue;
      const double* pa = tr_.pt(apex);
      const double* pu = tr_.pt(tr_.org(e));
      const double* pw = tr_.pt(tr_.dst(e));
      if ((pu[0] == x && pu[1] == y) || (pw[0] == x && pw[1] == y)) return false;
      if (geom::orient2d(pa, pu, m) != Sign::Positive ||
          geom::orient2d(pa, m, pw) != Sign::Positive) {
        return false;
      }
    }
    return true;
  }

  /// Queue what the new vertex m made bad: encroached subsegments around it (its own halves
  /// included when it split a segment) and its triangles.
  void after_insertion(Index m, bool on_segment) {
    const Index t0 = tr_.vtri[m];
    Index t = t0;
    for (std::size_t guard = 0; guard < 1u << 20; ++guard) {
      Index k = 0;
      while (tr_.tv[3 * t + k] != m) ++k;
      const Index h = 3 * t + k;
      if (tr_.seg[h] != kNoSegment && encroached(h)) {
        enc_.push_back({tr_.org(h), tr_.dst(h), false});
      }
      if (on_segment) {
        // The halves m-x: check them against the apex on the other side.
        const Index e = 3 * t + prev3(k);  // edge (m, next vertex)
        if (tr_.seg[e] != kNoSegment) {
          if (encroached(e)) enc_.push_back({tr_.org(e), tr_.dst(e), false});
          const Index o = tr_.adj[e];
          if (encroached(o)) enc_.push_back({tr_.org(o), tr_.dst(o), false});
        }
      }
      test_triangle(t);
      t = tr_.adj[3 * t + next3(k)] / 3;
      if (t == t0) break;
    }
  }

  void split_triangle(const BadTriangle& b) {
    const Index t = b.t;
    // The shortest edge p->q, with r the third vertex (counterclockwise p, q, r).
    Index e = 0;
    double best = INFINITY;
    for (Index i = 0; i < 3; ++i) {
      const double* a = tr_.pt(tr_.tv[3 * t + next3(i)]);
      const double* c = tr_.pt(tr_.tv[3 * t + prev3(i)]);
      const double l = sq(a[0] - c[0]) + sq(a[1] - c[1]);
      if (l < best) best = l, e = i;
    }
    if (std::sqrt(best) < s_.min_length) return;
    const double* p = tr_.pt(tr_.tv[3 * t + next3(e)]);
    const double* q = tr_.pt(tr_.tv[3 * t + prev3(e)]);
    const double* r = tr_.pt(tr_.tv[3 * t + e]);
    const double dx = q[0] - p[0], dy = q[1] - p[1];
    const double ex = r[0] - p[0], ey = r[1] - p[1];
    const double d2 = dx * dx + dy * dy, e2 = ex * ex + ey * ey;
    const double den = 2 * (dx * ey - dy * ex);
    if (!(den != 0)) return;
    double cx = (ey * d2 - dy * e2) / den;
    double cy = (dx * e2 - ex * d2) / den;
    if (quality_ && opt_.off_centers) {
      const double ox = 0.5 * dx - off_ * dy;
      const double oy = 0.5 * dy + off_ * dx;
      if (ox * ox + oy * oy < cx * cx + cy * cy) cx = ox, cy = oy;
    }
    const double c[2] = {p[0] + cx, p[1] + cy};
    const double* a0 = tr_.pt(tr_.tv[3 * t]);
    const double* a1 = tr_.pt(tr_.tv[3 * t + 1]);
    const double* a2 = tr_.pt(tr_.tv[3 * t + 2]);
    const double from[2] = {(a0[0] + a1[0] + a2[0]) / 3, (a0[1] + a1[1] + a2[1]) / 3};
    const Triangulation::Walk w = tr_.walk_straight(t, from, c);
    if (w.blocked != kNone) {
      enc_.push_back({tr_.org(w.blocked), tr_.dst(w.blocked), true});
      return;
    }
    if (w.tri == kNone) return;
    const Index t2 = w.tri;
    Index on_edge = kNone;
    for (Index i = 0; i < 3; ++i) {
      const Index x = tr_.tv[3 * t2 + i];
      if (tr_.pt(x)[0] == c[0] && tr_.pt(x)[1] == c[1]) return;
      const Index h = 3 * t2 + i;
      if (geom::orient2d(tr_.pt(tr_.org(h)), tr_.pt(tr_.dst(h)), c) == Sign::Zero) {
        if (tr_.seg[h] != kNoSegment) {
          enc_.push_back({tr_.org(h), tr_.dst(h), true});
          return;
        }
        on_edge = h;
      }
    }
    double hsize = 0;
    if (!s_.vertex_size.empty()) {
      // Barycentric interpolation of the target in t2.
      const Index v0 = tr_.tv[3 * t2], v1 = tr_.tv[3 * t2 + 1], v2 = tr_.tv[3 * t2 + 2];
      const double w0 = geom::orient2d_value(tr_.pt(v1), tr_.pt(v2), c);
      const double w1 = geom::orient2d_value(tr_.pt(v2), tr_.pt(v0), c);
      const double w2 = geom::orient2d_value(tr_.pt(v0), tr_.pt(v1), c);
      const double ws = w0 + w1 + w2;
      if (ws > 0) hsize = (w0 * size_at(v0) + w1 * size_at(v1) + w2 * size_at(v2)) / ws;
    }
    tr_.begin_transaction();
    const Index m = tr_.add_vertex(c[0], c[1], VertexKind::Free);
    if (on_edge != kNone) {
      tr_.insert_on_edge(on_edge, m);
    } else {
      tr_.insert_in_triangle(t2, m);
    }
    if (debug_) {
      const std::string problem = tr_.validate();
      if (!problem.empty()) {
        throw std::logic_error("refine2d: insertion " +
                               std::string(on_edge != kNone ? "on edge" : "in triangle") + ": " +
                               problem);
      }
    }
    // Withdraw the point if it encroaches a subsegment (Ruppert's rule).
    bool encroaches_any = false;
    const Index s0 = tr_.vtri[m];
    Index s = s0;
    for (std::size_t guard = 0; guard < 1u << 20; ++guard) {
      Index k = 0;
      while (tr_.tv[3 * s + k] != m) ++k;
      const Index h = 3 * s + k;
      if (tr_.seg[h] != kNoSegment && encroached(h)) {
        // Split even though no existing vertex encroaches it: the withdrawn point did.
        enc_.push_back({tr_.org(h), tr_.dst(h), true});
        encroaches_any = true;
      }
      s = tr_.adj[3 * s + next3(k)] / 3;
      if (s == s0) break;
    }
    if (encroaches_any) {
      tr_.rollback();
      return;
    }
    tr_.commit();
    if (!s_.vertex_size.empty()) s_.vertex_size.push_back(hsize);
    ++steiner_;
    after_insertion(m, false);
  }

  Triangulation& tr_;
  RefineSetup& s_;
  const Options2D& opt_;
  Report2D& report_;
  bool quality_ = false;
  /// DELMESH_MESH2D_DEBUG set: check the structure after every operation (slow).
  bool debug_ = std::getenv("DELMESH_MESH2D_DEBUG") != nullptr;
  double sin2_ = 0, lens_ = 0, off_ = 0;
  std::size_t budget_ = 0, steiner_ = 0;
  std::priority_queue<BadTriangle> bad_;
  std::deque<SegmentSplit> enc_;
};

}  // namespace

bool in_small_input_angle(const Triangulation& tr, const RefineSetup& setup, Index t) {
  Index e = 0;
  double best = INFINITY;
  for (Index i = 0; i < 3; ++i) {
    const double* a = tr.pt(tr.tv[3 * t + next3(i)]);
    const double* b = tr.pt(tr.tv[3 * t + prev3(i)]);
    const double l = sq(a[0] - b[0]) + sq(a[1] - b[1]);
    if (l < best) best = l, e = i;
  }
  const Index a = tr.tv[3 * t + next3(e)], b = tr.tv[3 * t + prev3(e)];
  // Triangle's rule: a segment vertex on each end, on different segments that share an input
  // vertex, at (nearly) the same distance from it.
  auto ends = [&](Index v, Index& s0, Index& s1) {
    s0 = s1 = kNone;
    if (tr.vkind[v] != VertexKind::Segment) return false;
    const Index sg = tr.vseg[v];
    if (sg == kNone || 2 * std::size_t(sg) + 1 >= setup.segment_ends.size()) return false;
    s0 = setup.segment_ends[2 * sg];
    s1 = setup.segment_ends[2 * sg + 1];
    return s0 != kNone;
  };
  Index a0, a1, b0, b1;
  if (!ends(a, a0, a1) || !ends(b, b0, b1)) return false;
  if (tr.vseg[a] == tr.vseg[b]) return false;
  Index joint = kNone;
  if (a0 == b0 || a0 == b1) joint = a0;
  if (a1 == b0 || a1 == b1) joint = a1;
  if (joint == kNone) return false;
  const double* j = tr.pt(joint);
  const double da = sq(tr.pt(a)[0] - j[0]) + sq(tr.pt(a)[1] - j[1]);
  const double db = sq(tr.pt(b)[0] - j[0]) + sq(tr.pt(b)[1] - j[1]);
  return da < 1.002 * db && da > 0.998 * db;
}

double min_angle_degrees(const Triangulation& tr, Index t) {
  const double* p[3] = {tr.pt(tr.tv[3 * t]), tr.pt(tr.tv[3 * t + 1]), tr.pt(tr.tv[3 * t + 2])};
  double best = 180;
  for (int i = 0; i < 3; ++i) {
    const double* a = p[i];
    const double* b = p[(i + 1) % 3];
    const double* c = p[(i + 2) % 3];
    const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
    const double ang = std::atan2(std::fabs(ux * vy - uy * vx), ux * vx + uy * vy);
    best = std::min(best, ang * 180.0 / M_PI);
  }
  return best;
}

void refine(Triangulation& tr, RefineSetup& setup, Report2D& report) {
  Refiner r(tr, setup, report);
  r.run();
  setup.steiner_limit_hit = r.budget_exhausted();
}

}  // namespace delmesh::mesh2d::detail
