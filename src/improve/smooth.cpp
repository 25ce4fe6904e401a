// Optimisation-based smoothing of one vertex (improve_detail.hpp: smooth_vertex).
//
// The objective is the smallest dihedral angle over the vertex's star, a max-min problem that
// is not differentiable where two angles tie for the minimum. Following Freitag, Jones and
// Plassmann ("An efficient parallel algorithm for mesh smoothing", 1995) and Freitag and
// Ollivier-Gooch ("Tetrahedral mesh improvement using swapping and smoothing", 1997), each step
//   1. collects the active set: the angles within a small margin of the current worst;
//   2. takes their gradients with respect to the vertex's frame coordinates (analytic:
//      vertex_move.hpp, dihedral_gradients; each angle is smooth where the tet is not flat);
//   3. searches along the smallest vector of the convex hull of those gradients, the steepest
//      direction that raises every active angle (zero: the point is optimal, stop);
//   4. predicts the step at which a non-active angle's linear model meets the active ones,
//      and halves it until the worst angle of the star strictly rises (exact orientation of
//      every tet is part of the evaluation: a non-positive tet scores 0).
// The vertex moves in its frame (vertex_move.hpp): in 3D, in its facet's plane, or along its
// subsegment strictly between the neighbouring vertices; keeping every star tet positive then
// also keeps every incident surface triangle's orientation within its plane.

#include <algorithm>
#include <cmath>
#include <limits>

#include "delmesh/geom/measures.hpp"
#include "improve/improve_detail.hpp"
#include "improve/vertex_move.hpp"

namespace delmesh::improve_detail {
namespace {

using geom::Vec3;

constexpr int kMaxIterations = 40;
constexpr int kMaxHalvings = 16;
/// Angles within this many degrees of the worst (or this fraction of it) are active.
constexpr double kActiveMarginDegrees = 0.05;
constexpr double kActiveMarginRelative = 0.01;
/// At most this many active angles (the smallest) enter the direction search.
constexpr std::size_t kMaxActive = 10;
/// Iterations stop when a step gains less than this (degrees).
constexpr double kMinGainDegrees = 1e-4;
/// A step moves the vertex by at most this fraction of its shortest incident edge.
constexpr double kMaxStepFraction = 0.3;

/// The point of smallest norm in the convex hull of `g` (vectors of R^3, unused frame
/// coordinates zero). The minimiser lies in the relative interior of the hull of at most
/// three of the points (four only when it is the origin): every subset of one, two or three
/// is tried, its affine minimiser kept when its barycentric weights are non-negative and it
/// satisfies the optimality condition g_j . x >= |x|^2 for every j.
Vec3 min_norm_in_hull(const std::vector<Vec3>& g) {
  double scale = 0;
  for (const Vec3& x : g) scale = std::max(scale, geom::norm2(x));
  const double eps = 1e-10 * scale;
  Vec3 best{0, 0, 0};
  double best_norm = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec3& x, const double* lambda, int n) {
    for (int i = 0; i < n; ++i)
      if (lambda[i] < -1e-10) return;
    const double xx = geom::norm2(x);
    if (xx >= best_norm) return;
    for (const Vec3& gj : g)
      if (geom::dot(gj, x) < xx - eps) return;
    best = x;
    best_norm = xx;
  };
  const std::size_t m = g.size();
  for (std::size_t i = 0; i < m; ++i) {
    const double l[1] = {1};
    consider(g[i], l, 1);
  }
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      // x = g_i + mu (g_j - g_i), mu = -g_i.d / d.d
      const Vec3 d = geom::sub(g[j], g[i]);
      const double dd = geom::norm2(d);
      if (!(dd > 1e-14 * scale)) continue;
      const double mu = -geom::dot(g[i], d) / dd;
      const double l[2] = {1 - mu, mu};
      consider(geom::add(g[i], geom::scale(d, mu)), l, 2);
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      for (std::size_t k = j + 1; k < m; ++k) {
        const Vec3 d1 = geom::sub(g[j], g[i]), d2 = geom::sub(g[k], g[i]);
        const double a11 = geom::dot(d1, d1), a12 = geom::dot(d1, d2), a22 = geom::dot(d2, d2);
        const double det = a11 * a22 - a12 * a12;
        if (!(det > 1e-12 * a11 * a22)) continue;
        const double r1 = -geom::dot(g[i], d1), r2 = -geom::dot(g[i], d2);
        const double mu1 = (r1 * a22 - r2 * a12) / det, mu2 = (a11 * r2 - a12 * r1) / det;
        const double l[3] = {1 - mu1 - mu2, mu1, mu2};
        consider(geom::add(g[i], geom::add(geom::scale(d1, mu1), geom::scale(d2, mu2))), l, 3);
      }
    }
  }
  // Nothing valid: the origin is in the hull (a tetrahedron of gradients around it).
  return std::isfinite(best_norm) ? best : Vec3{0, 0, 0};
}

struct Angle {
  double value;
  std::uint32_t tet;
  int edge;
};

}  // namespace

bool smooth_vertex(Context& ctx, VertexId v, std::vector<TetId>& changed) {
  if (ctx.freedom_of(v) == Freedom::Fixed) return false;
  std::vector<TetId>& star = ctx.scratch_tets;
  vertex_star(ctx.mesh(), v, star);
  VertexMove move;
  if (!setup_move(ctx, v, star, move)) return false;
  const int dim = move.dim;
  const std::size_t nt = move.tets.size();

  double y[3] = {0, 0, 0};
  Vec3 x = move.origin;
  const double start = move.worst_at(x);
  double current = start;

  std::vector<double> tet_min(nt);
  std::vector<std::array<double, 6>> angles(nt);
  std::vector<std::array<Vec3, 6>> grads(nt);
  std::vector<char> have_grad(nt);
  std::vector<Angle> order;
  std::vector<Vec3> active;

  for (int iter = 0; iter < kMaxIterations; ++iter) {
    // 1. the angles at x, and the active set
    double worst = std::numeric_limits<double>::infinity();
    // (the values of the last star scan when it looked at every tet at x)
    const bool known = move.scanned_full && move.scanned_at == x;
    for (std::size_t i = 0; i < nt; ++i) {
      tet_min[i] = known ? move.scanned[i] : move.min_angle_at(i, x);
      worst = std::min(worst, tet_min[i]);
    }
    // only the angles within reach of the worst matter below (the step is capped anyway), so
    // all six angles are computed only for the tets that have one there
    const double reach = worst + std::max(10.0, worst);
    order.clear();
    for (std::size_t i = 0; i < nt; ++i) {
      if (tet_min[i] > reach) continue;
      angles[i] = move.angles_at(i, x);
      for (int e = 0; e < 6; ++e)
        if (angles[i][e] <= reach) order.push_back({angles[i][e], std::uint32_t(i), e});
    }
    std::sort(order.begin(), order.end(),
              [](const Angle& a, const Angle& b) { return a.value < b.value; });

    // 2. gradients in the frame, for the tets that can limit the step
    std::fill(have_grad.begin(), have_grad.end(), 0);
    for (const Angle& a : order) {
      if (have_grad[a.tet]) continue;
      have_grad[a.tet] = 1;
      std::array<const double*, 4> p = move.tets[a.tet];
      p[move.slot[a.tet]] = x.data();
      const std::array<Vec3, 6> g = dihedral_gradients(p, move.slot[a.tet]);
      for (int e = 0; e < 6; ++e) {
        grads[a.tet][e] = Vec3{0, 0, 0};
        for (int k = 0; k < dim; ++k) grads[a.tet][e][k] = geom::dot(g[e], move.basis[k]);
      }
    }
    // 3. the direction: the smallest element of the hull of the active gradients. A zero one
    //    with a wide margin may only mean that an angle the vertex cannot change (e.g. one
    //    between its facet and a face away from it) is near the worst: narrow the margin.
    Vec3 d{0, 0, 0};
    double dd = 0, margin = std::max(kActiveMarginDegrees, kActiveMarginRelative * worst);
    for (; margin > 1e-7; margin *= 0.125) {
      active.clear();
      double gmax = 0;
      for (const Angle& a : order) {
        if (a.value > worst + margin || active.size() >= kMaxActive) break;
        active.push_back(grads[a.tet][a.edge]);
        gmax = std::max(gmax, geom::norm(active.back()));
      }
      d = min_norm_in_hull(active);
      dd = geom::norm2(d);
      if (dd > 0 && std::sqrt(dd) > 1e-9 * gmax) break;
      dd = 0;
    }
    if (!(dd > 0)) break;  // stationary

    // 4. the step: where a non-active angle's linear model meets worst + alpha |d|^2
    double alpha = kMaxStepFraction * move.shortest_edge / std::sqrt(dd);
    for (const Angle& a : order) {
      if (a.value <= worst + margin) continue;
      const double slope = geom::dot(grads[a.tet][a.edge], d);
      if (slope < dd) alpha = std::min(alpha, (a.value - worst) / (dd - slope));
    }
    bool stepped = false;
    for (int half = 0; half < kMaxHalvings; ++half, alpha *= 0.5) {
      double yt[3] = {y[0], y[1], y[2]};
      for (int k = 0; k < dim; ++k) yt[k] += alpha * d[k];
      if (!move.admissible(yt)) continue;
      const Vec3 xt = move.position(yt);
      const double value = move.worst_at(xt, current);
      if (value > current) {
        std::copy(yt, yt + 3, y);
        x = xt;
        stepped = value > current + kMinGainDegrees;
        current = value;
        break;
      }
    }
    if (!stepped) break;
  }
  if (!(current > start + kMinMoveGainDegrees)) return false;
  apply_move(ctx, move, x, star, changed);
  return true;
}

}  // namespace delmesh::improve_detail
