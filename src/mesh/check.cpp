/// \file
/// The validity checker (DESIGN.md §12): topology, orientation and local Delaunay tests of a
/// TetMesh, and the extra tests of a point set's Delaunay tetrahedralization (closed convex
/// hull, every point used, volume equal to an independently computed convex hull volume).
///
/// Everything is linear in the mesh size except `convex_hull_volume` (O(n log n) expected), so
/// the checker can run on every mesh a test makes, up to millions of tets.

#include "delmesh/mesh/check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "delmesh/geom/predicates.hpp"

namespace delmesh {

std::string CheckResult::message() const {
  std::string out;
  for (const auto& e : errors) {
    out += e;
    out += '\n';
  }
  if (truncated) out += "(more errors not shown)\n";
  return out;
}

namespace {

/// Collects error lines up to kMaxCheckErrors; `full()` lets loops stop early.
class Reporter {
 public:
  explicit Reporter(CheckResult& r) : r_(r) {}
  template <class... Args>
  void add(const Args&... args) {
    if (r_.errors.size() >= kMaxCheckErrors) {
      r_.truncated = true;
      return;
    }
    std::ostringstream os;
    (os << ... << args);
    r_.errors.push_back(os.str());
  }
  bool full() const { return r_.truncated; }
  std::size_t count() const { return r_.errors.size(); }

 private:
  CheckResult& r_;
};

/// Prints a vertex id, "G" for the vertex at infinity.
struct V {
  VertexId v;
};
std::ostream& operator<<(std::ostream& os, V v) {
  if (v.v == kGhost) return os << 'G';
  if (v.v == kNone) return os << "none";
  return os << v.v;
}

/// Prints "tet t (a b c d)".
struct T {
  const TetMesh& m;
  TetId t;
};
std::ostream& operator<<(std::ostream& os, T t) {
  os << "tet " << t.t << " (";
  for (int i = 0; i < 4; ++i) os << (i ? " " : "") << V{t.m.vertex(t.t, i)};
  return os << ')';
}

/// Prints "face f (a b c)" of tet t, vertices in kFaceVertex order.
struct F {
  const TetMesh& m;
  TetId t;
  int f;
};
std::ostream& operator<<(std::ostream& os, F f) {
  os << "face " << f.f << " (";
  for (int i = 0; i < 3; ++i) os << (i ? " " : "") << V{f.m.vertex(f.t, kFaceVertex[f.f][i])};
  return os << ')';
}

std::array<VertexId, 3> face_vertices(const TetMesh& m, TetId t, int f) {
  return {m.vertex(t, kFaceVertex[f][0]), m.vertex(t, kFaceVertex[f][1]),
          m.vertex(t, kFaceVertex[f][2])};
}

/// 0: q is (p0,p2,p1) up to rotation (the same face seen from the other side, as required);
/// 1: q is p up to rotation (same orientation); 2: different vertex sets.
int compare_faces(const std::array<VertexId, 3>& p, const std::array<VertexId, 3>& q) {
  for (int k = 0; k < 3; ++k) {
    if (q[k] != p[0]) continue;
    const VertexId q1 = q[(k + 1) % 3], q2 = q[(k + 2) % 3];
    if (q1 == p[2] && q2 == p[1]) return 0;
    if (q1 == p[1] && q2 == p[2]) return 1;
    return 2;
  }
  return 2;
}

/// Six times the signed volume of (a,b,c,d) in long double, relative to a (no exactness
/// needed: used for volume sums compared with a relative tolerance).
long double signed_volume6(const double* a, const double* b, const double* c, const double* d) {
  const long double bx = (long double)b[0] - a[0], by = (long double)b[1] - a[1],
                    bz = (long double)b[2] - a[2];
  const long double cx = (long double)c[0] - a[0], cy = (long double)c[1] - a[1],
                    cz = (long double)c[2] - a[2];
  const long double dx = (long double)d[0] - a[0], dy = (long double)d[1] - a[1],
                    dz = (long double)d[2] - a[2];
  return bx * (cy * dz - cz * dy) - by * (cx * dz - cz * dx) + bz * (cx * dy - cy * dx);
}

/// Per-slot state found by the topology pass and used by the later levels.
enum SlotBits : std::uint8_t {
  kSlotLive = 1u << 0,      ///< not deleted
  kSlotVertsOk = 1u << 1,   ///< vertex ids valid, kGhost only at index 3, no repeats
  kSlotFace0Ok = 1u << 2,   ///< face f linked symmetrically with matching vertices: bit 2+f
  kSlotInverted = 1u << 6,  ///< real tet with orient3d <= 0
};

bool sizes_ok(const TetMesh& m, Reporter& rep) {
  const std::size_t before = rep.count();
  const std::size_t slots = m.tet_flags.size();
  if (m.coords.size() % 3 != 0)
    rep.add("size: coords has ", m.coords.size(), " entries, not 3 per vertex");
  const std::size_t nv = m.coords.size() / 3;
  if (m.vertex_tet.size() != nv)
    rep.add("size: vertex_tet has ", m.vertex_tet.size(), " entries for ", nv, " vertices");
  if (m.tet_vertices.size() != 4 * slots)
    rep.add("size: tet_vertices has ", m.tet_vertices.size(), " entries for ", slots, " tet slots");
  if (m.tet_adjacent.size() != 4 * slots)
    rep.add("size: tet_adjacent has ", m.tet_adjacent.size(), " entries for ", slots, " tet slots");
  if (!m.tet_region.empty() && m.tet_region.size() != slots)
    rep.add("size: tet_region has ", m.tet_region.size(), " entries for ", slots, " tet slots");
  if (nv >= kGhost) rep.add("size: ", nv, " vertices do not fit 32-bit ids");
  if (slots >= (std::size_t(1) << 30)) rep.add("size: ", slots, " tet slots do not fit face ids");
  return rep.count() == before;
}

/// Topology level. Fills `state` (one byte per slot).
void check_topology(const TetMesh& m, std::vector<std::uint8_t>& state, Reporter& rep) {
  const std::size_t slots = m.num_tet_slots();
  const std::size_t nv = m.num_vertices();
  state.assign(slots, 0);

  // Free list: exactly the deleted slots, each once.
  std::size_t deleted = 0;
  for (TetId t = 0; t < slots; ++t) {
    const std::uint8_t fl = m.tet_flags[t];
    if (fl & kTetDeleted) {
      ++deleted;
      state[t] = 0;
    } else {
      state[t] = kSlotLive;
    }
    if (fl & ~(kTetDeleted | kTetMarked))
      rep.add("flags: tet ", t, " has unknown flag bits ", int(fl));
    if (!(fl & kTetDeleted) && (fl & kTetMarked))
      rep.add("flags: tet ", t, " still has the scratch bit kTetMarked set");
  }
  {
    std::vector<std::uint8_t> on_list(slots, 0);
    for (std::size_t i = 0; i < m.free_tets.size() && !rep.full(); ++i) {
      const TetId t = m.free_tets[i];
      if (t >= slots) {
        rep.add("free list: entry ", i, " is tet ", t, ", beyond the ", slots, " slots");
        continue;
      }
      if (on_list[t]) rep.add("free list: tet ", t, " is listed twice");
      on_list[t] = 1;
      if (!m.is_deleted(t)) rep.add("free list: tet ", t, " is listed but not deleted");
    }
    if (deleted != m.free_tets.size())
      rep.add("free list: ", deleted, " deleted tets but ", m.free_tets.size(),
              " free list entries");
    for (TetId t = 0; t < slots && !rep.full(); ++t)
      if (m.is_deleted(t) && !on_list[t]) rep.add("free list: deleted tet ", t, " is not listed");
  }

  // Vertices of each live tet.
  for (TetId t = 0; t < slots && !rep.full(); ++t) {
    if (!(state[t] & kSlotLive)) continue;
    bool ok = true;
    for (int i = 0; i < 4; ++i) {
      const VertexId v = m.vertex(t, i);
      if (v == kGhost) {
        if (i != 3) {
          rep.add("vertex id: ", T{m, t}, " has the ghost vertex at local index ", i,
                  " (only index 3 may be kGhost)");
          ok = false;
        }
      } else if (v >= nv) {
        rep.add("vertex id: ", T{m, t}, " vertex ", i, " is ", V{v}, ", beyond the ", nv,
                " vertices");
        ok = false;
      }
    }
    for (int i = 0; i < 4 && ok; ++i)
      for (int j = i + 1; j < 4; ++j)
        if (m.vertex(t, i) == m.vertex(t, j)) {
          rep.add("repeated vertex: ", T{m, t}, " has vertex ", V{m.vertex(t, i)},
                  " at local indices ", i, " and ", j);
          ok = false;
          break;
        }
    if (ok) state[t] |= kSlotVertsOk;
  }

  // Adjacency: symmetric, live neighbours, the same three vertices in opposite orientation.
  for (TetId t = 0; t < slots && !rep.full(); ++t) {
    if (!(state[t] & kSlotVertsOk)) continue;
    for (int f = 0; f < 4; ++f) {
      const FaceId a = m.adjacent(t, f);
      if (a == kNone) continue;  // open face: allowed in sub-meshes
      const TetId u = a >> 2;
      const int g = int(a & 3);
      if (u >= slots) {
        rep.add("adjacency: ", T{m, t}, " ", F{m, t, f}, " points to tet ", u, ", beyond the ",
                slots, " slots");
        continue;
      }
      if (!(state[u] & kSlotLive)) {
        rep.add("adjacency: ", T{m, t}, " ", F{m, t, f}, " points to deleted tet ", u);
        continue;
      }
      if (u == t) {
        rep.add("adjacency: ", T{m, t}, " ", F{m, t, f}, " points to the same tet's face ", g);
        continue;
      }
      const FaceId back = m.adjacent(u, g);
      if (back != 4 * t + FaceId(f)) {
        rep.add("asymmetric adjacency: ", T{m, t}, " face ", f, " -> tet ", u, " face ", g,
                ", but tet ", u, " face ", g, " -> ",
                back == kNone
                    ? std::string("none")
                    : "tet " + std::to_string(back >> 2) + " face " + std::to_string(back & 3));
        continue;
      }
      if (!(state[u] & kSlotVertsOk)) continue;
      const int cmp = compare_faces(face_vertices(m, t, f), face_vertices(m, u, g));
      if (cmp == 0) {
        state[t] |= std::uint8_t(kSlotFace0Ok << f);
      } else if (cmp == 1) {
        if (t < u)  // report each pair once
          rep.add("face mismatch: ", T{m, t}, " ", F{m, t, f}, " and ", T{m, u}, " ", F{m, u, g},
                  " have the same orientation (a tet is inverted)");
      } else if (t < u) {
        rep.add("face mismatch: ", T{m, t}, " ", F{m, t, f}, " is linked to ", T{m, u}, " ",
                F{m, u, g}, " with different vertices");
      }
    }
  }

  // Vertex hints: kNone or a live tet containing the vertex.
  for (VertexId v = 0; v < m.vertex_tet.size() && !rep.full(); ++v) {
    const TetId h = m.vertex_tet[v];
    if (h == kNone) continue;
    if (h >= slots) {
      rep.add("vertex hint: vertex ", v, " -> tet ", h, ", beyond the ", slots, " slots");
    } else if (!(state[h] & kSlotLive)) {
      rep.add("vertex hint: vertex ", v, " -> deleted tet ", h);
    } else {
      bool has = false;
      for (int i = 0; i < 4; ++i) has |= m.vertex(h, i) == v;
      if (!has) rep.add("vertex hint: vertex ", v, " -> ", T{m, h}, ", which does not contain it");
    }
  }
}

/// Geometry level: real tets positively oriented, ghosts sit on a real tet's face.
void check_geometry(const TetMesh& m, std::vector<std::uint8_t>& state, Reporter& rep) {
  const std::size_t slots = m.num_tet_slots();
  for (VertexId v = 0; v < m.num_vertices() && !rep.full(); ++v) {
    const double* p = m.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      rep.add("coordinates: vertex ", v, " is not finite (", p[0], ", ", p[1], ", ", p[2], ")");
  }
  if (rep.count() > 0) return;  // predicates are meaningless on NaN or infinity
  for (TetId t = 0; t < slots && !rep.full(); ++t) {
    if (!(state[t] & kSlotVertsOk)) continue;
    if (m.is_ghost(t)) {
      const FaceId a = m.adjacent(t, 3);
      if (a == kNone) {
        rep.add("ghost: ", T{m, t}, " has no neighbour across face 3");
      } else if ((state[t] & (kSlotFace0Ok << 3)) && m.is_ghost(a >> 2)) {
        rep.add("ghost: ", T{m, t}, " face 3 is linked to ghost ", T{m, a >> 2},
                " instead of a real tet");
      }
      continue;
    }
    const Sign s = geom::orient3d(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                  m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
    if (s != Sign::Positive) {
      state[t] |= kSlotInverted;
      rep.add("inverted tet: ", T{m, t}, " has orient3d ",
              s == Sign::Zero ? "zero (flat)" : "negative");
    }
  }
}

/// Delaunay level: across every face between two real, valid tets, the neighbour's opposite
/// vertex is outside the circumsphere under the SoS insphere (vertex ids as indices). Local
/// Delaunay everywhere implies the triangulation is Delaunay (Delaunay's lemma).
void check_delaunay(const TetMesh& m, const std::vector<std::uint8_t>& state, Reporter& rep) {
  const std::size_t slots = m.num_tet_slots();
  for (TetId t = 0; t < slots && !rep.full(); ++t) {
    const std::uint8_t st = state[t];
    if (!(st & kSlotVertsOk) || (st & kSlotInverted) || m.is_ghost(t)) continue;
    const VertexId v0 = m.vertex(t, 0), v1 = m.vertex(t, 1), v2 = m.vertex(t, 2),
                   v3 = m.vertex(t, 3);
    for (int f = 0; f < 4; ++f) {
      if (!(st & (kSlotFace0Ok << f))) continue;
      const FaceId a = m.adjacent(t, f);
      const TetId u = a >> 2;
      if (u < t) continue;  // each interior face once
      if (m.is_ghost(u) || (state[u] & kSlotInverted)) continue;
      const VertexId e = m.vertex(u, int(a & 3));
      if (e == m.vertex(t, f)) {
        rep.add("not Delaunay: ", T{m, t}, " and ", T{m, u}, " have the same four vertices");
        continue;
      }
      const Sign s = geom::insphere_sos(m.point(v0), m.point(v1), m.point(v2), m.point(v3),
                                        m.point(e), v0, v1, v2, v3, e);
      if (s != Sign::Negative)
        rep.add("not Delaunay: vertex ", e, " of ", T{m, u}, " is inside the circumsphere of ",
                T{m, t}, " across its ", F{m, t, f});
    }
  }
}

// ----------------------------------------------------------------------------------------------
// Quickhull with exact visibility.

/// Incremental convex hull (Quickhull's furthest-point order with outside sets). Hull faces
/// are triangles (a,b,c) oriented like ghost tets: orient3d(a,b,c,q) < 0 for interior q. A point
/// is outside a face iff orient3d(a,b,c,p) > 0 exactly; points on a face's plane are never
/// outside, so coplanar and duplicate points are dropped without tolerances. The strictly
/// visible faces of a convex polytope from an outside point form a disk, found by a flood fill
/// from the face that owns the point; its boundary (the horizon) is a simple cycle.
class QuickHull {
 public:
  explicit QuickHull(std::span<const double> xyz)
      : p_(xyz.data()), n_(static_cast<std::uint32_t>(xyz.size() / 3)) {}

  double volume() {
    if (!initial_simplex()) return 0.0;
    while (!stack_.empty()) {
      const std::uint32_t f = stack_.back();
      stack_.pop_back();
      if (!faces_[f].alive || faces_[f].outside.empty()) continue;
      add_point(f);
    }
    // Sum of the tets (o, a, b, c) over hull faces, o inside the hull.
    long double sum = 0, comp = 0;
    for (const Face& fc : faces_) {
      if (!fc.alive) continue;
      const long double term = signed_volume6(o_, pt(fc.v[0]), pt(fc.v[1]), pt(fc.v[2]));
      const long double y = term - comp;  // Kahan summation
      const long double s = sum + y;
      comp = (s - sum) - y;
      sum = s;
    }
    return static_cast<double>(sum / 6);
  }

 private:
  struct Face {
    std::uint32_t v[3] = {0, 0, 0};
    std::uint32_t nb[3] = {kNone, kNone, kNone};  ///< face across edge e = (v[e], v[e+1])
    std::uint32_t mark = 0;
    bool alive = true;
    std::uint32_t far = 0;
    double far_value = -std::numeric_limits<double>::infinity();
    std::vector<std::uint32_t> outside;
  };

  const double* pt(std::uint32_t i) const { return p_ + 3 * std::size_t(i); }

  Sign side(const Face& f, std::uint32_t q) const {
    return geom::orient3d(pt(f.v[0]), pt(f.v[1]), pt(f.v[2]), pt(q));
  }
  /// A float approximation of orient3d, to pick the furthest point of an outside set.
  double approx(const Face& f, std::uint32_t q) const {
    return static_cast<double>(signed_volume6(pt(f.v[0]), pt(f.v[1]), pt(f.v[2]), pt(q)));
  }
  void assign(std::uint32_t fi, std::uint32_t q) {
    Face& f = faces_[fi];
    const double d = approx(f, q);
    if (f.outside.empty() || d > f.far_value) {
      f.far_value = d;
      f.far = q;
    }
    f.outside.push_back(q);
  }

  bool collinear(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
    // Exactly collinear iff all three coordinate projections are.
    const double* A = pt(a);
    const double* B = pt(b);
    const double* C = pt(c);
    for (int k = 0; k < 3; ++k) {
      const int i = k, j = (k + 1) % 3;
      const double a2[2] = {A[i], A[j]}, b2[2] = {B[i], B[j]}, c2[2] = {C[i], C[j]};
      if (geom::orient2d(a2, b2, c2) != Sign::Zero) return false;
    }
    return true;
  }

  bool initial_simplex() {
    if (n_ < 4) return false;
    std::uint32_t i0 = 0;
    for (std::uint32_t i = 1; i < n_; ++i)
      if (pt(i)[0] < pt(i0)[0]) i0 = i;
    auto dist2 = [&](std::uint32_t i) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += (pt(i)[k] - pt(i0)[k]) * (pt(i)[k] - pt(i0)[k]);
      return s;
    };
    std::uint32_t i1 = i0;
    double best = 0;
    for (std::uint32_t i = 0; i < n_; ++i)
      if (const double d = dist2(i); d > best) best = d, i1 = i;
    if (i1 == i0) {  // float distances all zero: look for any exactly different point
      for (std::uint32_t i = 0; i < n_ && i1 == i0; ++i)
        if (pt(i)[0] != pt(i0)[0] || pt(i)[1] != pt(i0)[1] || pt(i)[2] != pt(i0)[2]) i1 = i;
      if (i1 == i0) return false;
    }
    auto cross2 = [&](std::uint32_t i) {
      const double* a = pt(i0);
      const double* b = pt(i1);
      const double* c = pt(i);
      const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
      const double wx = c[0] - a[0], wy = c[1] - a[1], wz = c[2] - a[2];
      const double x = uy * wz - uz * wy, y = uz * wx - ux * wz, z = ux * wy - uy * wx;
      return x * x + y * y + z * z;
    };
    std::uint32_t i2 = kNone;
    best = 0;
    for (std::uint32_t i = 0; i < n_; ++i)
      if (const double d = cross2(i); d > best) best = d, i2 = i;
    if (i2 == kNone || collinear(i0, i1, i2)) {
      i2 = kNone;
      for (std::uint32_t i = 0; i < n_ && i2 == kNone; ++i)
        if (!collinear(i0, i1, i)) i2 = i;
      if (i2 == kNone) return false;
    }
    std::uint32_t i3 = kNone;
    double best3 = 0;
    for (std::uint32_t i = 0; i < n_; ++i) {
      const double d =
          std::fabs(static_cast<double>(signed_volume6(pt(i0), pt(i1), pt(i2), pt(i))));
      if (d > best3) best3 = d, i3 = i;
    }
    if (i3 == kNone || geom::orient3d(pt(i0), pt(i1), pt(i2), pt(i3)) == Sign::Zero) {
      i3 = kNone;
      for (std::uint32_t i = 0; i < n_ && i3 == kNone; ++i)
        if (geom::orient3d(pt(i0), pt(i1), pt(i2), pt(i)) != Sign::Zero) i3 = i;
      if (i3 == kNone) return false;
    }
    if (geom::orient3d(pt(i0), pt(i1), pt(i2), pt(i3)) == Sign::Negative) std::swap(i0, i1);
    const std::uint32_t s[4] = {i0, i1, i2, i3};
    for (int k = 0; k < 3; ++k) o_[k] = (pt(i0)[k] + pt(i1)[k] + pt(i2)[k] + pt(i3)[k]) / 4;

    // The four outward faces of the positive tet s, in the mesh's kFaceVertex order.
    for (int f = 0; f < 4; ++f) {
      Face fc;
      for (int i = 0; i < 3; ++i) fc.v[i] = s[kFaceVertex[f][i]];
      faces_.push_back(std::move(fc));
    }
    for (std::uint32_t a = 0; a < 4; ++a)
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t u = faces_[a].v[e], w = faces_[a].v[(e + 1) % 3];
        for (std::uint32_t b = 0; b < 4; ++b)
          for (int g = 0; g < 3; ++g)
            if (faces_[b].v[g] == w && faces_[b].v[(g + 1) % 3] == u) faces_[a].nb[e] = b;
      }
    for (std::uint32_t i = 0; i < n_; ++i) {
      if (i == i0 || i == i1 || i == i2 || i == i3) continue;
      for (std::uint32_t f = 0; f < 4; ++f)
        if (side(faces_[f], i) == Sign::Positive) {
          assign(f, i);
          break;
        }
    }
    for (std::uint32_t f = 0; f < 4; ++f)
      if (!faces_[f].outside.empty()) stack_.push_back(f);
    start_of_.assign(n_, kNone);
    return true;
  }

  void add_point(std::uint32_t f0) {
    const std::uint32_t p = faces_[f0].far;
    const std::uint32_t vis_mark = ++stamp_;
    const std::uint32_t hid_mark = ++stamp_;
    visible_.clear();
    visible_.push_back(f0);
    faces_[f0].mark = vis_mark;
    for (std::size_t k = 0; k < visible_.size(); ++k) {
      const std::uint32_t fv = visible_[k];
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t nb = faces_[fv].nb[e];
        Face& g = faces_[nb];
        if (g.mark == vis_mark || g.mark == hid_mark) continue;
        if (side(g, p) == Sign::Positive) {
          g.mark = vis_mark;
          visible_.push_back(nb);
        } else {
          g.mark = hid_mark;
        }
      }
    }
    // Cone from p over the horizon. New face (u, w, p) for horizon edge u->w of a visible face.
    created_.clear();
    for (const std::uint32_t fv : visible_) {
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t nb = faces_[fv].nb[e];
        if (faces_[nb].mark == vis_mark) continue;
        const std::uint32_t u = faces_[fv].v[e], w = faces_[fv].v[(e + 1) % 3];
        const auto id = static_cast<std::uint32_t>(faces_.size());
        Face nf;
        nf.v[0] = u;
        nf.v[1] = w;
        nf.v[2] = p;
        nf.nb[0] = nb;
        nf.nb[1] = nf.nb[2] = kNone;
        faces_.push_back(std::move(nf));
        Face& out = faces_[nb];
        for (int j = 0; j < 3; ++j)
          if (out.nb[j] == fv) out.nb[j] = id;
        start_of_[u] = id;
        created_.push_back(id);
      }
    }
    for (const std::uint32_t id : created_) {
      const std::uint32_t next = start_of_[faces_[id].v[1]];
      faces_[id].nb[1] = next;
      faces_[next].nb[2] = id;
    }
    // Hand the outside points of the removed faces to the new faces (or drop them: a point
    // above a removed face and above no new face is inside the new hull).
    for (const std::uint32_t fv : visible_) {
      std::vector<std::uint32_t> pts;
      pts.swap(faces_[fv].outside);
      faces_[fv].alive = false;
      for (const std::uint32_t q : pts) {
        if (q == p) continue;
        for (const std::uint32_t id : created_)
          if (side(faces_[id], q) == Sign::Positive) {
            assign(id, q);
            break;
          }
      }
    }
    for (const std::uint32_t id : created_)
      if (!faces_[id].outside.empty()) stack_.push_back(id);
  }

  const double* p_;
  std::uint32_t n_;
  double o_[3] = {0, 0, 0};
  std::vector<Face> faces_;
  std::vector<std::uint32_t> stack_, visible_, created_, start_of_;
  std::uint32_t stamp_ = 0;
};

}  // namespace

CheckResult check(const TetMesh& mesh, CheckLevel level) {
  CheckResult result;
  Reporter rep(result);
  if (!sizes_ok(mesh, rep)) return result;
  std::vector<std::uint8_t> state;
  check_topology(mesh, state, rep);
  if (level == CheckLevel::Topology || rep.full()) return result;
  check_geometry(mesh, state, rep);
  if (level == CheckLevel::Geometry || rep.full()) return result;
  check_delaunay(mesh, state, rep);
  return result;
}

CheckResult check_point_set_triangulation(const TetMesh& m, std::span<const VertexId> dup) {
  CheckResult result = check(m, CheckLevel::Topology);
  if (!result.ok()) return result;
  Reporter rep(result);
  const std::size_t nv = m.num_vertices();
  for (const double x : m.coords)
    if (!std::isfinite(x)) {
      rep.add("coordinates: the mesh has non-finite coordinates");
      return result;
    }
  const std::size_t slots = m.num_tet_slots();

  // duplicate_of: maps every point to its first copy, with equal coordinates.
  bool dup_ok = dup.size() == nv;
  if (!dup_ok) rep.add("duplicate_of: ", dup.size(), " entries for ", nv, " vertices");
  for (VertexId i = 0; dup_ok && i < nv && !rep.full(); ++i) {
    const VertexId d = dup[i];
    if (d > i) {
      rep.add("duplicate_of: point ", i, " maps to ", V{d}, ", not an earlier point");
      dup_ok = false;
    } else if (dup[d] != d) {
      rep.add("duplicate_of: point ", i, " maps to ", d, ", which is itself a duplicate");
      dup_ok = false;
    } else if (d != i) {
      const double* a = m.point(i);
      const double* b = m.point(d);
      if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2])
        rep.add("duplicate_of: point ", i, " maps to ", d, " but their coordinates differ");
    }
  }

  if (dup_ok && !rep.full()) {
    // Points marked distinct have distinct coordinates: sort them and compare neighbours.
    std::vector<VertexId> order;
    order.reserve(nv);
    for (VertexId i = 0; i < nv; ++i)
      if (dup[i] == i) order.push_back(i);
    auto less = [&](VertexId a, VertexId b) {
      const double* p = m.point(a);
      const double* q = m.point(b);
      return std::lexicographical_compare(p, p + 3, q, q + 3);
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t k = 1; k < order.size() && !rep.full(); ++k)
      if (!less(order[k - 1], order[k]))
        rep.add("duplicate_of: points ", std::min(order[k - 1], order[k]), " and ",
                std::max(order[k - 1], order[k]),
                " have equal coordinates but are both marked distinct");
  }

  // Closed by ghosts; ghosts sit on real tets and form a connected sphere.
  std::size_t real = 0, ghosts = 0;
  bool closed = true;
  std::vector<std::uint8_t> used(nv, 0);  // bit 0: used by a live tet, bit 1: on the hull
  for (TetId t = 0; t < slots; ++t) {
    if (m.is_deleted(t)) continue;
    const bool g = m.is_ghost(t);
    (g ? ghosts : real) += 1;
    for (int i = 0; i < (g ? 3 : 4); ++i) used[m.vertex(t, i)] |= g ? 3 : 1;
    for (int f = 0; f < 4; ++f)
      if (m.adjacent(t, f) == kNone) {
        rep.add("open face: ", T{m, t}, " ", F{m, t, f}, " has no neighbour");
        closed = false;
      }
  }
  if (real == 0) rep.add("empty: the mesh has no real tet");
  if (!closed || real == 0) return result;  // the hull tests below assume a closed mesh

  TetId first_ghost = kNone;
  for (TetId t = 0; t < slots && !rep.full(); ++t) {
    if (m.is_deleted(t) || !m.is_ghost(t)) continue;
    if (first_ghost == kNone) first_ghost = t;
    const TetId r = m.adjacent(t, 3) >> 2;
    if (m.is_ghost(r)) rep.add("hull: ghost ", T{m, t}, " has a ghost across face 3");
  }
  if (ghosts == 0) {
    rep.add("hull: no ghost tets close the mesh");
    return result;
  }
  {
    // Connected: flood fill across ghost faces 0..2.
    std::vector<std::uint8_t> seen(slots, 0);
    std::vector<TetId> queue{first_ghost};
    seen[first_ghost] = 1;
    for (std::size_t k = 0; k < queue.size(); ++k)
      for (int f = 0; f < 3; ++f) {
        const TetId u = m.adjacent(queue[k], f) >> 2;
        if (!seen[u] && m.is_ghost(u)) seen[u] = 1, queue.push_back(u);
      }
    if (queue.size() != ghosts)
      rep.add("hull: the ", ghosts, " ghost tets form more than one component (", queue.size(),
              " reachable from ghost ", first_ghost, ")");
    // Sphere: V - E + F = 2 with E = 3F/2 (each hull edge in exactly two hull triangles).
    std::size_t hull_vertices = 0;
    for (VertexId v = 0; v < nv; ++v) hull_vertices += (used[v] & 2) ? 1 : 0;
    const long long chi =
        (long long)hull_vertices - (long long)(3 * ghosts / 2) + (long long)ghosts;
    if (ghosts % 2 != 0 || chi != 2)
      rep.add("hull: ", hull_vertices, " vertices, ", ghosts, " triangles: Euler characteristic ",
              chi, ", not 2 (not a sphere)");
  }

  // Local convexity: across each hull edge, the far vertex of the neighbouring hull triangle is
  // not strictly outside this one's plane.
  for (TetId t = 0; t < slots && !rep.full(); ++t) {
    if (m.is_deleted(t) || !m.is_ghost(t)) continue;
    const double* a = m.point(m.vertex(t, 0));
    const double* b = m.point(m.vertex(t, 1));
    const double* c = m.point(m.vertex(t, 2));
    for (int f = 0; f < 3; ++f) {
      const FaceId adj = m.adjacent(t, f);
      const TetId u = adj >> 2;
      if (u < t) continue;  // the relation is symmetric for a convex pair; test once
      const VertexId x = m.vertex(u, int(adj & 3));
      if (x == kGhost) continue;  // reported as a face mismatch by the topology pass
      if (geom::orient3d(a, b, c, m.point(x)) == Sign::Positive)
        rep.add("convexity: hull vertex ", x, " of ghost ", T{m, u},
                " is outside the plane of ghost ", T{m, t});
    }
  }

  // Points: every distinct one a vertex, no duplicate one, all inside the hull's bounding box.
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity();
    hi[k] = -lo[k];
  }
  for (VertexId v = 0; v < nv; ++v)
    if (used[v] & 2)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], m.point(v)[k]);
        hi[k] = std::max(hi[k], m.point(v)[k]);
      }
  for (VertexId v = 0; v < nv && !rep.full(); ++v) {
    const double* p = m.point(v);
    for (int k = 0; k < 3; ++k)
      if (!(p[k] >= lo[k] && p[k] <= hi[k])) {
        rep.add("bounding box: point ", v, " (", p[0], ", ", p[1], ", ", p[2],
                ") lies outside the bounding box of the hull vertices");
        break;
      }
    if (!dup_ok) continue;
    if (dup[v] == v && !(used[v] & 1)) rep.add("unused point: point ", v, " is a vertex of no tet");
    if (dup[v] != v && (used[v] & 1))
      rep.add("used duplicate: point ", v, " (a copy of ", dup[v], ") is a vertex of a tet");
  }
  if (rep.full()) return result;

  // Volume against an independent convex hull of the points.
  long double sum = 0, comp = 0;
  for (TetId t = 0; t < slots; ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    const long double term = signed_volume6(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                            m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
    const long double y = term - comp;
    const long double s = sum + y;
    comp = (s - sum) - y;
    sum = s;
  }
  const double mesh_volume = static_cast<double>(sum / 6);
  const double hull_volume = convex_hull_volume(m.coords);
  const double diff = std::fabs(mesh_volume - hull_volume);
  if (!(diff <= 1e-9 * std::max(std::fabs(mesh_volume), std::fabs(hull_volume)))) {
    std::ostringstream os;
    os.precision(17);
    os << "volume: real tets sum to " << mesh_volume << ", the convex hull of the points has "
       << hull_volume << " (relative difference " << diff / std::max(std::fabs(hull_volume), 1e-300)
       << ")";
    rep.add(os.str());
  }
  return result;
}

double convex_hull_volume(std::span<const double> xyz) {
  return QuickHull(xyz).volume();
}

std::vector<std::array<VertexId, 4>> canonical_tets(const TetMesh& m) {
  std::vector<std::array<VertexId, 4>> out;
  out.reserve(m.num_tet_slots());
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    std::array<VertexId, 4> v = {m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2), m.vertex(t, 3)};
    // Bring the smallest id to the front with an even permutation: a 3-cycle of positions
    // (0, k, j) for some other j, which keeps the orientation.
    int k = 0;
    for (int i = 1; i < 4; ++i)
      if (v[i] < v[k]) k = i;
    if (k != 0) {
      const int j = k == 1 ? 2 : 1;  // any third position
      // (v0, vk, vj) -> (vk, vj, v0): cyclic rotation of three entries is even.
      const VertexId a = v[0], b = v[k], c = v[j];
      v[0] = b;
      v[k] = c;
      v[j] = a;
    }
    // Rotate the last three cyclically (even) so the smallest of them comes second.
    const int r = v[2] < v[1] ? (v[3] < v[2] ? 2 : 1) : (v[3] < v[1] ? 2 : 0);
    for (int i = 0; i < r; ++i) {
      const VertexId a = v[1];
      v[1] = v[2];
      v[2] = v[3];
      v[3] = a;
    }
    out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace delmesh
