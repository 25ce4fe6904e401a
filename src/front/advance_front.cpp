#include "delmesh/front/advance_front.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <string>

#include "delmesh/error.hpp"
#include "delmesh/geom/predicates.hpp"
#include "front/face_table.hpp"
#include "front/point_octree.hpp"
#include "mesh/stopwatch.hpp"

namespace delmesh {
namespace {

using front_detail::FaceTable;
using front_detail::TripleKey;

/// Unit roundoff of double.
constexpr double kU = std::numeric_limits<double>::epsilon() * 0.5;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Children visited first: the query's own octant, then the three sharing a face with it,
/// then those sharing an edge, then the opposite one (as XOR masks on the octant code).
constexpr int kVisitOrder[8] = {0, 1, 2, 4, 3, 5, 6, 7};

inline void sub(const double* p, const double* q, double* r) {
  r[0] = p[0] - q[0];
  r[1] = p[1] - q[1];
  r[2] = p[2] - q[2];
}
inline void cross(const double* p, const double* q, double* r) {
  r[0] = p[1] * q[2] - p[2] * q[1];
  r[1] = p[2] * q[0] - p[0] * q[2];
  r[2] = p[0] * q[1] - p[1] * q[0];
}
inline double dot(const double* p, const double* q) {
  return p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
}

std::array<VertexId, 3> face_of(const TetMesh& m, FaceId F) {
  const TetId t = F >> 2;
  const int f = static_cast<int>(F & 3);
  const auto& fv = kFaceVertex[f];
  return {m.vertex(t, fv[0]), m.vertex(t, fv[1]), m.vertex(t, fv[2])};
}

std::string face_text(const std::array<VertexId, 3>& f) {
  // Appended piece by piece: GCC 12 reports a false -Wrestrict on `"(" + std::string` under the
  // sanitizer flags (GCC bug 105329).
  std::string s = "(";
  s += std::to_string(f[0]);
  s += ", ";
  s += std::to_string(f[1]);
  s += ", ";
  s += std::to_string(f[2]);
  s += ")";
  return s;
}

/// True iff (x,y,z) is a cyclic rotation of (p,q,r) reversed, i.e. the two triangles have the
/// same vertices and opposite orientations.
bool opposite(const std::array<VertexId, 3>& f, const std::array<VertexId, 3>& g) {
  for (int s = 0; s < 3; ++s)
    if (g[0] == f[s] && g[1] == f[(s + 2) % 3] && g[2] == f[(s + 1) % 3]) return true;
  return false;
}

/// The face queue: a stack (depth first), a FIFO (breadth first), or a sweep: buckets of
/// slabs along one axis taken in increasing order, each a stack. A face pushed behind the
/// current slab goes into the current one, so the sweep never moves backwards.
class FaceQueue {
 public:
  explicit FaceQueue(FrontOptions::Order order) : order_(order) {}
  /// Sweep set-up: `axis`, range [lo, hi] of the coordinate, about `slabs` slabs.
  void set_sweep(int axis, double lo, double hi, std::size_t slabs) {
    axis_ = axis;
    lo_ = lo;
    slabs = std::max<std::size_t>(slabs, 1);
    inv_h_ = hi > lo ? double(slabs) / (hi - lo) : 0.0;
    buckets_.assign(slabs, {});
    current_ = 0;
  }
  int axis() const { return axis_; }
  /// `key` is the face's centroid coordinate along the sweep axis (ignored by other orders).
  void push(FaceId f, double key) {
    switch (order_) {
      case FrontOptions::Order::BreadthFirst:
        deque_.push_back(f);
        return;
      case FrontOptions::Order::DepthFirst:
        stack_.push_back(f);
        return;
      case FrontOptions::Order::Sweep: {
        const double x = (key - lo_) * inv_h_;
        std::size_t b =
            x > 0 ? static_cast<std::size_t>(std::min(x, double(buckets_.size() - 1))) : 0;
        b = std::max(b, current_);
        buckets_[b].push_back(f);
        ++size_;
        return;
      }
    }
  }
  bool empty() const {
    switch (order_) {
      case FrontOptions::Order::BreadthFirst:
        return deque_.empty();
      case FrontOptions::Order::DepthFirst:
        return stack_.empty();
      case FrontOptions::Order::Sweep:
        return size_ == 0;
    }
    return true;
  }
  FaceId pop() {
    FaceId f = kNone;
    switch (order_) {
      case FrontOptions::Order::BreadthFirst:
        f = deque_.front();
        deque_.pop_front();
        break;
      case FrontOptions::Order::DepthFirst:
        f = stack_.back();
        stack_.pop_back();
        break;
      case FrontOptions::Order::Sweep:
        while (buckets_[current_].empty()) ++current_;
        f = buckets_[current_].back();
        buckets_[current_].pop_back();
        --size_;
        break;
    }
    return f;
  }

 private:
  FrontOptions::Order order_;
  std::vector<FaceId> stack_;
  std::deque<FaceId> deque_;
  std::vector<std::vector<FaceId>> buckets_;
  std::size_t current_ = 0, size_ = 0;
  int axis_ = 0;
  double lo_ = 0, inv_h_ = 0;
};

class Filler {
 public:
  Filler(TetMesh& mesh, const FrontOptions& options, FrontStats& stats, std::vector<TetId>* created)
      : m_(mesh), opt_(options), st_(stats), created_(created), queue_(options.order) {}

  void run(std::span<const FaceId> front, std::span<const VertexId> points);

 private:
  void check_front(std::span<const FaceId> front);
  VertexId find_fourth(VertexId ia, VertexId ib, VertexId ic);

  TetMesh& m_;
  const FrontOptions& opt_;
  FrontStats& st_;
  std::vector<TetId>* created_;
  FaceQueue queue_;
  PointOctree tree_;
  std::vector<std::uint32_t> stack_;
};

void Filler::check_front(std::span<const FaceId> front) {
  for (const FaceId F : front) {
    const TetId t = F >> 2;
    if (F == kNone || t >= m_.num_tet_slots() || m_.is_deleted(t))
      throw FrontError(
          FrontError::Reason::NotOpen, {kNone, kNone, kNone},
          "advance_front: face handle " + std::to_string(F) + " is not a face of a live tet");
    if (m_.tet_adjacent[F] != kNone)
      throw FrontError(FrontError::Reason::NotOpen, face_of(m_, F),
                       "advance_front: front face " + face_text(face_of(m_, F)) +
                           " is not open (it already has a neighbour)");
  }
  // Closed: every directed edge (u,v) is used as often as (v,u) (a non-manifold edge where two
  // parts of the region touch is used twice in each direction).
  std::vector<std::pair<std::uint64_t, std::uint32_t>> edges;
  edges.reserve(3 * front.size());
  for (std::uint32_t i = 0; i < front.size(); ++i) {
    const auto f = face_of(m_, front[i]);
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::uint64_t(f[k]) << 32 | f[(k + 1) % 3], i);
  }
  std::sort(edges.begin(), edges.end());
  auto count = [&](std::uint64_t key) {
    auto lo = std::lower_bound(edges.begin(), edges.end(), std::make_pair(key, std::uint32_t(0)));
    std::size_t n = 0;
    while (lo != edges.end() && lo->first == key) ++lo, ++n;
    return n;
  };
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    const std::uint64_t key = edges[i].first;
    const auto u = static_cast<VertexId>(key >> 32), v = static_cast<VertexId>(key);
    const std::size_t back = count(std::uint64_t(v) << 32 | u);
    if (back != j - i) {
      const auto f = face_of(m_, front[edges[i].second]);
      throw FrontError(FrontError::Reason::OpenFront, f,
                       "advance_front: the front is not closed: front face " + face_text(f) +
                           " has edge (" + std::to_string(u) + ", " + std::to_string(v) +
                           "), used " + std::to_string(j - i) + " time(s) while (" +
                           std::to_string(v) + ", " + std::to_string(u) + ") is used " +
                           std::to_string(back) + " time(s)");
    }
    i = j;
  }
}

void Filler::run(std::span<const FaceId> front, std::span<const VertexId> points) {
  check_front(front);
  st_.front_faces = front.size();

  // Candidates: the given points and the front's vertices.
  std::vector<VertexId> cand(points.begin(), points.end());
  cand.reserve(points.size() + 3 * front.size());
  for (const FaceId F : front)
    for (const VertexId v : face_of(m_, F)) cand.push_back(v);
  std::sort(cand.begin(), cand.end());
  cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
  for (const VertexId v : cand)
    if (v >= m_.num_vertices())
      throw Error(
          ErrorKind::InvalidArgument,
          "advance_front: candidate vertex " + std::to_string(v) + " is not a vertex of the mesh");
  st_.points = cand.size();

  auto t0 = std::chrono::steady_clock::now();
  tree_.build(m_.coords, cand, opt_.bucket_size);
  st_.octree_seconds = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  if (!tree_.empty()) {
    const PointOctree::Box& root = tree_.boxes()[0];
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (root.hi[k] - root.lo[k] > root.hi[axis] - root.lo[axis]) axis = k;
    // Slabs about one point spacing thick.
    const auto slabs = static_cast<std::size_t>(std::cbrt(double(cand.size()))) + 1;
    queue_.set_sweep(axis, root.lo[axis], root.hi[axis], slabs);
  }
  const int axis = queue_.axis();
  auto key_of = [&](const std::array<VertexId, 3>& f) {
    return (m_.point(f[0])[axis] + m_.point(f[1])[axis] + m_.point(f[2])[axis]) / 3;
  };

  // Volume the front encloses (divergence theorem; front normals point inwards), a guard
  // against overlapping fronts, together with the bound on the number of tetrahedra of any
  // triangulation of V points, (V^2 - 3V - 2)/2, which makes every run terminate.
  double enclosed6 = 0, abs6 = 0;
  {
    const double* o = m_.point(face_of(m_, front.empty() ? 0 : front[0])[0]);
    for (const FaceId F : front) {
      const auto f = face_of(m_, F);
      double a[3], b[3], c[3], bc[3];
      sub(m_.point(f[0]), o, a);
      sub(m_.point(f[1]), o, b);
      sub(m_.point(f[2]), o, c);
      cross(b, c, bc);
      const double d = dot(a, bc);
      enclosed6 -= d;
      abs6 += std::fabs(d);
    }
  }
  const double volume_limit6 = enclosed6 + 1e-6 * abs6;
  const double V = static_cast<double>(cand.size());
  const double max_tets = V * V / 2 + 4;
  double built6 = 0;

  FaceTable table(2 * front.size() + 16);
  for (const FaceId F : front) {
    const auto f = face_of(m_, F);
    const TripleKey key = TripleKey::of(f[0], f[1], f[2]);
    const FaceId G = table.take(key);
    if (G == kNone) {
      table.insert(key, F);
      queue_.push(F, key_of(f));
    } else if (opposite(f, face_of(m_, G))) {
      // The same triangle faces both ways: the region between is empty there.
      m_.link(F >> 2, static_cast<int>(F & 3), G >> 2, static_cast<int>(G & 3));
      ++st_.merges;
    } else {
      throw FrontError(
          FrontError::Reason::Overlap, f,
          "advance_front: front face " + face_text(f) + " appears twice with the same orientation");
    }
  }

  while (!queue_.empty()) {
    const FaceId F = queue_.pop();
    if (m_.tet_adjacent[F] != kNone) continue;  // closed by a merge after it was queued
    const auto f = face_of(m_, F);
    table.take(TripleKey::of(f[0], f[1], f[2]));
    const VertexId p = find_fourth(f[0], f[1], f[2]);
    if (p == kNone)
      throw FrontError(FrontError::Reason::NoInnerPoint, f,
                       "advance_front: no candidate point lies strictly on the inner side of "
                       "front face " +
                           face_text(f));
    {
      double u[3], v[3], w[3], n[3];
      sub(m_.point(f[1]), m_.point(f[0]), u);
      sub(m_.point(f[2]), m_.point(f[0]), v);
      sub(m_.point(p), m_.point(f[0]), w);
      cross(u, v, n);
      built6 += dot(n, w);
    }
    if (built6 > volume_limit6 || double(st_.tets) + 1 > max_tets)
      throw FrontError(FrontError::Reason::Overlap, f,
                       "advance_front: the front overlaps itself: the tetrahedra built at front "
                       "face " +
                           face_text(f) + " exceed the volume the front encloses");
    const TetId t = m_.new_tet(f[0], f[1], f[2], p);
    ++st_.tets;
    if (created_) created_->push_back(t);
    m_.link(t, 3, F >> 2, static_cast<int>(F & 3));
    for (int i = 0; i < 4; ++i) m_.vertex_tet[m_.vertex(t, i)] = t;
    for (int i = 0; i < 3; ++i) {
      const FaceId Fi = 4 * t + static_cast<FaceId>(i);
      const auto g = face_of(m_, Fi);
      const TripleKey key = TripleKey::of(g[0], g[1], g[2]);
      const FaceId G = table.take(key);
      if (G == kNone) {
        table.insert(key, Fi);
        queue_.push(Fi, key_of(g));
        continue;
      }
      if (!opposite(g, face_of(m_, G)))
        throw FrontError(FrontError::Reason::Overlap, g,
                         "advance_front: the front overlaps itself: face " + face_text(g) +
                             " of a new tetrahedron is already on the front with the same "
                             "orientation");
      m_.link(t, i, G >> 2, static_cast<int>(G & 3));
      ++st_.merges;
    }
  }
  st_.fill_seconds = seconds_since(t0);
}

/// The Delaunay fourth point of front face (a,b,c): the candidate p with orient3d(a,b,c,p) > 0
/// whose sphere through a,b,c,p holds no other such candidate (insphere_sos, vertex ids as
/// indices). Among the spheres through a,b,c the candidates are totally ordered by the centre
/// offset along the inner normal; a better candidate lies inside the current one's sphere and
/// on the inner side, so the search visits only octree nodes whose box meets that sphere and
/// that half-space. Nodes are visited nearest-first from a point just inside the face, so the
/// first candidate is close and its sphere already small.
VertexId Filler::find_fourth(VertexId ia, VertexId ib, VertexId ic) {
  const double* a = m_.point(ia);
  const double* b = m_.point(ib);
  const double* c = m_.point(ic);
  double u[3], v[3], n[3], bc[3];
  sub(b, a, u);
  sub(c, a, v);
  sub(c, b, bc);
  cross(u, v, n);
  const double uu = dot(u, u), vv = dot(v, v);
  const double nlen = std::sqrt(dot(n, n));
  const double edge = (std::sqrt(uu) + std::sqrt(vv) + std::sqrt(dot(bc, bc))) / 3;
  double q[3];
  for (int k = 0; k < 3; ++k)
    q[k] = (a[k] + b[k] + c[k]) / 3 + (nlen > 0 ? 0.5 * edge * n[k] / nlen : 0.0);
  const double amax = std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])});

  VertexId best = kNone;
  const double* pbest = nullptr;
  double C[3] = {q[0], q[1], q[2]};
  double R2 = kInf;

  // Sphere through a,b,c,p relative to a, with a radius enlarged by a bound on the rounding of
  // the centre, so that every point strictly inside the exact sphere passes the tests below.
  auto set_sphere = [&](const double* p) {
    double w[3], vw[3], wu[3];
    sub(p, a, w);
    cross(v, w, vw);
    cross(w, u, wu);
    const double ww = dot(w, w);
    const double den = 2 * dot(u, vw);
    double x[3];
    for (int k = 0; k < 3; ++k) x[k] = (uu * vw[k] + vv * wu[k] + ww * n[k]) / den;
    const double r = std::sqrt(dot(x, x));
    const double kappa = 2 * std::sqrt(uu * vv * ww) / std::fabs(den);
    const double L = std::sqrt(std::max({uu, vv, ww}));
    const double delta = 64 * kU * kappa * (L + r) + 8 * kU * (amax + r);
    const double rp = (r + 2 * delta) * (1 + 1e-12);
    if (!(rp < kInf)) {
      R2 = kInf;
      return;
    }
    for (int k = 0; k < 3; ++k) C[k] = a[k] + x[k];
    R2 = rp * rp;
  };

  const auto& nodes = tree_.nodes();
  if (nodes.empty()) return kNone;

  auto scan_leaf = [&](const PointOctree::Node& nd) {
    for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
      const double* p = tree_.xyz(i);
      const double dx = p[0] - C[0], dy = p[1] - C[1], dz = p[2] - C[2];
      if (dx * dx + dy * dy + dz * dz > R2) continue;
      const VertexId id = tree_.id(i);
      if (id == ia || id == ib || id == ic) continue;
      ++st_.points_tested;
      if (geom::orient3d(a, b, c, p) != Sign::Positive) continue;
      if (best != kNone) {
        ++st_.insphere_calls;
        if (geom::insphere_sos(a, b, c, pbest, p, ia, ib, ic, best, id) != Sign::Positive) continue;
      }
      best = id;
      pbest = p;  // the octree copy: same values, local in memory
      set_sphere(pbest);
    }
  };
  // A node can hold a better point only if its box meets the current sphere and is not wholly
  // on the outer side of the face's plane (tested at the box corner farthest along n).
  const auto& boxes = tree_.boxes();
  auto may_hold = [&](std::uint32_t node) {
    const PointOctree::Box& bx = boxes[node];
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double e = std::max(double(bx.lo[k]) - C[k], C[k] - double(bx.hi[k]));
      if (e > 0) d2 += e * e;
    }
    if (d2 > R2) return false;
    double s = 0, sa = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = n[k] * (double(n[k] > 0 ? bx.hi[k] : bx.lo[k]) - a[k]);
      s += t;
      sa += std::fabs(t);
    }
    return s >= -1e-12 * sa;
  };
  auto octant_of_q = [&](const PointOctree::Node& nd) {
    return int(q[0] >= nd.mid[0]) | int(q[1] >= nd.mid[1]) << 1 | int(q[2] >= nd.mid[2]) << 2;
  };

  // First the bucket nearest the query point, reached by a plain descent: its candidate gives
  // a small sphere before the pruned traversal starts. The descent records the cells of the
  // nodes on the path (children split their parent's cell at `mid`; a point on a split plane
  // goes to the upper side), so the traversal can start at the deepest node whose cell holds
  // the whole sphere: every point inside the sphere is in that node's subtree.
  struct PathEntry {
    std::uint32_t node;
    double lo[3], hi[3];
  };
  PathEntry path[PointOctree::kMaxDepth + 2];
  int depth = 0;
  path[0].node = 0;
  for (int k = 0; k < 3; ++k) {
    path[0].lo[k] = -kInf;
    path[0].hi[k] = kInf;
  }
  while (!nodes[path[depth].node].is_leaf()) {
    const PointOctree::Node& nd = nodes[path[depth].node];
    const int o = octant_of_q(nd);
    int oc = o;
    for (const int k : kVisitOrder)
      if (nd.mask & (1u << (o ^ k))) {
        oc = o ^ k;
        break;
      }
    PathEntry& e = path[depth + 1];
    e.node = nd.child(oc);
    for (int k = 0; k < 3; ++k) {
      e.lo[k] = (oc >> k & 1) ? double(nd.mid[k]) : path[depth].lo[k];
      e.hi[k] = (oc >> k & 1) ? path[depth].hi[k] : double(nd.mid[k]);
    }
    ++depth;
  }
  const std::uint32_t first_leaf = path[depth].node;
  ++st_.nodes_visited;
  scan_leaf(nodes[first_leaf]);

  int start = 0;
  if (best != kNone && R2 < kInf) {
    const double r = std::sqrt(R2);
    for (int d = depth; d > 0; --d) {
      const PathEntry& e = path[d];
      bool inside = true;
      for (int k = 0; k < 3; ++k) inside = inside && e.lo[k] < C[k] - r && C[k] + r < e.hi[k];
      if (inside) {
        start = d;
        break;
      }
    }
  }
  if (start == depth) return best;  // the sphere lies in the first bucket's cell

  stack_.clear();
  stack_.push_back(path[start].node);
  while (!stack_.empty()) {
    const PointOctree::Node& nd = nodes[stack_.back()];
    const std::uint32_t id = stack_.back();
    stack_.pop_back();
    if (nd.is_leaf()) {
      if (id != first_leaf && may_hold(id)) {
        ++st_.nodes_visited;
        scan_leaf(nd);
      }
      continue;
    }
    ++st_.nodes_visited;
    const int o = octant_of_q(nd);
    // Octants the sphere's bounding box reaches, from the split point alone (children's cells
    // are the octants, so the other children cannot hold a point of the sphere).
    unsigned reach = nd.mask;
    if (R2 < kInf) {
      const double r = std::sqrt(R2);
      for (int k = 0; k < 3; ++k) {
        const double m = nd.mid[k];
        if (C[k] + r < m) reach &= k == 0 ? 0x55u : k == 1 ? 0x33u : 0x0Fu;  // lower side only
        if (C[k] - r > m) reach &= k == 0 ? 0xAAu : k == 1 ? 0xCCu : 0xF0u;  // upper side only
      }
    }
    for (int j = 7; j >= 0; --j) {
      const int oc = o ^ kVisitOrder[j];
      if (!(reach & (1u << oc))) continue;
      const std::uint32_t child = nd.child(oc);
      if (may_hold(child)) stack_.push_back(child);
    }
  }
  return best;
}

}  // namespace

FrontStats advance_front(TetMesh& mesh, std::span<const FaceId> front,
                         std::span<const VertexId> points, const FrontOptions& options,
                         std::vector<TetId>* created) {
  FrontStats stats;
  Filler filler(mesh, options, stats, created);
  filler.run(front, points);
  return stats;
}

}  // namespace delmesh
