// The frame of a vertex move and the star evaluation shared by smoothing and perturbation
// (vertex_move.hpp).

#include "improve/vertex_move.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "delmesh/geom/measures.hpp"

namespace delmesh::improve_detail {
namespace {

using geom::Vec3;

/// Two unit vectors spanning the plane with unit normal n; the other two axes when n is an
/// axis, so moves keep the plane's coordinate exactly.
void plane_basis(const Vec3& n, Vec3& u, Vec3& w) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(n[k]) == 1) {
      u = Vec3{0, 0, 0};
      w = Vec3{0, 0, 0};
      u[(k + 1) % 3] = 1;
      w[(k + 2) % 3] = 1;
      return;
    }
  }
  int k = 0;  // the axis least aligned with n
  for (int j = 1; j < 3; ++j)
    if (std::abs(n[j]) < std::abs(n[k])) k = j;
  Vec3 e{0, 0, 0};
  e[k] = 1;
  u = geom::cross(n, e);
  u = geom::scale(u, 1 / geom::norm(u));
  w = geom::cross(n, u);
  w = geom::scale(w, 1 / geom::norm(w));
}

}  // namespace

Vec3 VertexMove::position(const double* y) const {
  Vec3 x = origin;
  for (int j = 0; j < dim; ++j)
    for (int k = 0; k < 3; ++k) x[k] += y[j] * basis[j][k];
  return x;
}

bool VertexMove::admissible(const double* y) const {
  for (int j = 0; j < dim; ++j)
    if (!std::isfinite(y[j])) return false;
  return dim != 1 || (y[0] > lo && y[0] < hi);
}

double VertexMove::worst_at(const Vec3& x, double cut) const {
  double worst = std::numeric_limits<double>::infinity();
  const std::size_t n = tets.size();
  const std::size_t first = hot < n ? hot : 0;
  scanned.resize(n);
  scanned_full = false;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = first + k < n ? first + k : first + k - n;
    std::array<const double*, 4> p = tets[i];
    p[slot[i]] = x.data();
    scanned[i] = min_dihedral(p[0], p[1], p[2], p[3]);
    worst = std::min(worst, scanned[i]);
    if (worst <= cut) {
      hot = i;
      return worst;
    }
  }
  // Every value is above cut >= 0: every tet is positively oriented.
  scanned_full = cut >= 0;
  scanned_at = x;
  return worst;
}

double VertexMove::min_angle_at(std::size_t i, const Vec3& x) const {
  std::array<const double*, 4> p = tets[i];
  p[slot[i]] = x.data();
  return geom::tet_min_dihedral(p[0], p[1], p[2], p[3]);
}

std::array<double, 6> VertexMove::angles_at(std::size_t i, const Vec3& x) const {
  std::array<const double*, 4> p = tets[i];
  p[slot[i]] = x.data();
  return geom::tet_dihedral_angles(p[0], p[1], p[2], p[3]);
}

std::array<Vec3, 6> dihedral_gradients(const std::array<const double*, 4>& p, int s) {
  constexpr double kDegrees = 180 / 3.14159265358979323846;
  // outward unit normals of the four faces
  std::array<Vec3, 4> normal;
  for (int f = 0; f < 4; ++f) {
    const auto& fv = kFaceVertex[f];
    const Vec3 n = geom::cross(geom::sub(p[fv[1]], p[fv[0]]), geom::sub(p[fv[2]], p[fv[0]]));
    const double len = geom::norm(n);
    normal[f] = len > 0 ? geom::scale(n, 1 / len) : Vec3{0, 0, 0};
  }
  std::array<Vec3, 6> grad{};
  for (int e = 0; e < 6; ++e) {
    const int i = geom::kTetEdges[e][0], j = geom::kTetEdges[e][1];
    const int k = geom::kTetEdgeFaces[e][0], l = geom::kTetEdgeFaces[e][1];
    const Vec3 edge = geom::sub(p[j], p[i]);
    const double ee = geom::norm2(edge);
    if (!(ee > 0)) continue;
    // d theta / d p_w for w = k, l: the normal of the face through w (opposite the other)
    // over w's distance from the edge line.
    auto off_edge = [&](int w, int other, double& foot) {
      const Vec3 r = geom::sub(p[w], p[i]);
      foot = geom::dot(r, edge) / ee;
      const double dist = geom::norm(geom::sub(r, geom::scale(edge, foot)));
      return dist > 0 ? geom::scale(normal[other], kDegrees / dist) : Vec3{0, 0, 0};
    };
    double sk = 0, sl = 0;
    const Vec3 gk = off_edge(k, l, sk);
    const Vec3 gl = off_edge(l, k, sl);
    if (s == k) {
      grad[e] = gk;
    } else if (s == l) {
      grad[e] = gl;
    } else if (s == i) {
      grad[e] = geom::add(geom::scale(gk, -(1 - sk)), geom::scale(gl, -(1 - sl)));
    } else {
      grad[e] = geom::add(geom::scale(gk, -sk), geom::scale(gl, -sl));
    }
  }
  return grad;
}

bool setup_move(const Context& ctx, VertexId v, const std::vector<TetId>& star, VertexMove& move) {
  const TetMesh& mesh = ctx.mesh();
  move.v = v;
  move.tets.clear();
  move.slot.clear();
  switch (ctx.freedom_of(v)) {
    case Freedom::Free:
      move.dim = 3;
      break;
    case Freedom::Facet:
      move.dim = 2;
      break;
    case Freedom::Segment:
      move.dim = 1;
      break;
    case Freedom::Fixed:
      move.dim = 0;
      return false;
  }
  if (star.empty()) return false;
  const double* p = mesh.point(v);
  move.origin = Vec3{p[0], p[1], p[2]};
  double shortest = std::numeric_limits<double>::infinity();
  for (TetId t : star) {
    if (mesh.is_ghost(t)) return false;
    std::array<const double*, 4> q{};
    int s = -1;
    for (int i = 0; i < 4; ++i) {
      const VertexId w = mesh.vertex(t, i);
      q[i] = mesh.point(w);
      if (w == v) {
        s = i;
      } else {
        shortest = std::min(shortest, geom::distance(p, q[i]));
      }
    }
    if (s < 0) return false;
    move.tets.push_back(q);
    move.slot.push_back(s);
  }
  move.shortest_edge = shortest;
  if (!(shortest > 0) || !std::isfinite(shortest)) return false;

  if (move.dim == 3) {
    move.basis = {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  } else if (move.dim == 2) {
    move.basis[2] = Vec3{0, 0, 0};
    plane_basis(ctx.axis[v], move.basis[0], move.basis[1]);
  } else {
    const Vec3& u = ctx.axis[v];
    move.basis = {u, Vec3{0, 0, 0}, Vec3{0, 0, 0}};
    const auto [a, b] = ctx.segment_neighbors[v];
    if (a >= mesh.num_vertices() || b >= mesh.num_vertices()) return false;
    const double ta = geom::dot(geom::sub(mesh.point(a), p), u);
    const double tb = geom::dot(geom::sub(mesh.point(b), p), u);
    move.lo = std::min(ta, tb);
    move.hi = std::max(ta, tb);
    if (!(move.lo < 0 && move.hi > 0)) return false;
  }
  return true;
}

void apply_move(Context& ctx, const VertexMove& move, const Vec3& x, const std::vector<TetId>& star,
                std::vector<TetId>& changed) {
  double* p = ctx.mesh().coords.data() + 3 * std::size_t(move.v);
  p[0] = x[0], p[1] = x[1], p[2] = x[2];
  for (const TetId t : star) ctx.forget_angle(t);
  changed.insert(changed.end(), star.begin(), star.end());
}

}  // namespace delmesh::improve_detail
