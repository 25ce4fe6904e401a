// Random perturbation of one vertex (improve_detail.hpp: perturb_vertex).
//
// Where smoothing stops at a local optimum of the star's worst angle (or where the active
// gradients cancel), a random move may still raise it, and often opens the way for a flip or
// a further smoothing step (the perturber of CGAL's Mesh_3, Tournois et al. 2009, moves a
// sliver's vertex along random and gradient directions in the same spirit). Trials are drawn in
// the vertex's frame (vertex_move.hpp: 3D, its facet's plane, or its subsegment), at radii
// shrinking from a fifth of the shortest incident edge; the best trial that raises the star's
// worst angle is kept once a radius has produced one. Every trial is evaluated with exact
// orientation of every star tet (a non-positive tet scores 0).

#include <algorithm>
#include <cmath>
#include <random>

#include "improve/improve_detail.hpp"
#include "improve/vertex_move.hpp"

namespace delmesh::improve_detail {
namespace {

constexpr double kRadii[] = {0.2, 0.1, 0.05, 0.02};
constexpr int kTriesPerRadius = 8;

}  // namespace

bool perturb_vertex(Context& ctx, VertexId v, std::vector<TetId>& changed) {
  if (ctx.freedom_of(v) == Freedom::Fixed) return false;
  std::vector<TetId>& star = ctx.scratch_tets;
  vertex_star(ctx.mesh(), v, star);
  VertexMove move;
  if (!setup_move(ctx, v, star, move)) return false;
  const double start = move.worst_at(move.origin);
  double best = start;
  geom::Vec3 best_x = move.origin;
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> uniform(0.25, 1);
  for (double fraction : kRadii) {
    const double radius = fraction * move.shortest_edge;
    for (int trial = 0; trial < kTriesPerRadius; ++trial) {
      double y[3] = {0, 0, 0};
      double len = 0;
      for (int k = 0; k < move.dim; ++k) {
        y[k] = gauss(ctx.rng);
        len += y[k] * y[k];
      }
      len = std::sqrt(len);
      if (!(len > 0)) continue;
      const double r = radius * uniform(ctx.rng) / len;
      for (int k = 0; k < move.dim; ++k) y[k] *= r;
      if (!move.admissible(y)) continue;
      const geom::Vec3 x = move.position(y);
      const double value = move.worst_at(x, best);
      if (value > best) {
        best = value;
        best_x = x;
      }
    }
    if (best > start + kMinMoveGainDegrees) break;
  }
  if (!(best > start + kMinMoveGainDegrees)) return false;
  apply_move(ctx, move, best_x, star, changed);
  return true;
}

}  // namespace delmesh::improve_detail
