// The improve layer's shared state (improve_detail.hpp): vertex freedoms read off a MeshResult,
// vertex stars, the dihedral-angle measure every operation compares, face_marker upkeep.

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "delmesh/geom/constructions.hpp"
#include "delmesh/geom/measures.hpp"
#include "delmesh/geom/predicates.hpp"
#include "improve/improve_detail.hpp"

namespace delmesh::improve_detail {
namespace {

using geom::Vec3;

/// Relative tolerance of the collinearity and coplanarity tests: Steiner points lie on their
/// segment or facet up to the rounding of a midpoint or circumcenter (a few ulps of the
/// coordinates), far below any real corner or crease.
constexpr double kFlatTolerance = 1e-10;

Vec3 unit(const Vec3& v) {
  const double n = geom::norm(v);
  return n > 0 ? geom::scale(v, 1 / n) : Vec3{0, 0, 0};
}

/// Largest coordinate magnitude of p.
double magnitude(const double* p) {
  return std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
}

/// A unit vector with exactly one non-zero component is snapped to that axis (±1), so a move
/// in the plane of an axis-aligned facet keeps the constant coordinate bit-identical.
Vec3 snap_axis(Vec3 n) {
  int nonzero = 0;
  for (double c : n) nonzero += c != 0;
  if (nonzero == 1)
    for (double& c : n) c = c > 0 ? 1 : (c < 0 ? -1 : 0);
  return n;
}

}  // namespace

Context make_context(MeshResult& result, unsigned seed) {
  Context ctx;
  ctx.result = &result;
  ctx.rng.seed(seed);
  const TetMesh& mesh = result.mesh;
  const std::size_t nv = mesh.num_vertices();
  ctx.freedom.assign(nv, Freedom::Free);
  ctx.axis.assign(nv, Vec3{0, 0, 0});
  ctx.segment_neighbors.assign(nv, {kNone, kNone});

  for (const std::vector<VertexId>* list : {&result.input_vertex, &result.extra_vertex})
    for (VertexId v : *list)
      if (v != kNone && v < nv) ctx.freedom[v] = Freedom::Fixed;

  // Subsegments: count them per vertex, remember the first two other ends.
  std::vector<std::uint8_t> on_segment(nv, 0);
  for (std::size_t i = 0; i + 1 < result.segments.size(); i += 2) {
    const VertexId e[2] = {result.segments[i], result.segments[i + 1]};
    for (int k = 0; k < 2; ++k) {
      const VertexId v = e[k];
      if (v >= nv) continue;
      if (on_segment[v] < 2) ctx.segment_neighbors[v][on_segment[v]] = e[1 - k];
      if (on_segment[v] < 255) ++on_segment[v];
    }
  }
  for (VertexId v = 0; v < nv; ++v) {
    if (on_segment[v] == 0) continue;
    bool collinear = false;
    const VertexId a = ctx.segment_neighbors[v][0], b = ctx.segment_neighbors[v][1];
    if (ctx.freedom[v] != Freedom::Fixed && on_segment[v] == 2 && a < nv && b < nv) {
      // p within rounding of the line ab, strictly between a and b.
      const double* p = mesh.point(v);
      const Vec3 ab = geom::sub(mesh.point(b), mesh.point(a));
      const Vec3 ap = geom::sub(p, mesh.point(a));
      const double len = geom::norm(ab);
      const double t = geom::dot(ap, ab);
      const double dist = geom::norm(geom::cross(ab, ap)) / (len > 0 ? len : 1);
      const double scale =
          std::max({magnitude(p), magnitude(mesh.point(a)), magnitude(mesh.point(b))});
      collinear =
          len > 0 && t > 0 && t < len * len && dist <= kFlatTolerance * len + 64 * 0x1p-53 * scale;
      if (collinear) ctx.axis[v] = snap_axis(unit(ab));
    }
    ctx.freedom[v] = collinear ? Freedom::Segment : Freedom::Fixed;
    if (!collinear) ctx.segment_neighbors[v] = {kNone, kNone};
  }

  // Surface triangles: per vertex (no subsegment, not fixed) the Newell-like sum of area
  // vectors as the normal, then a coplanarity check of every incident triangle's vertices.
  std::vector<Vec3> normal(nv, Vec3{0, 0, 0});
  std::vector<std::uint8_t> on_surface(nv, 0);
  const auto& tris = result.surface_triangles;
  for (std::size_t i = 0; i + 2 < tris.size(); i += 3) {
    const Vec3 area = geom::triangle_area_vector(mesh.point(tris[i]), mesh.point(tris[i + 1]),
                                                 mesh.point(tris[i + 2]));
    for (int k = 0; k < 3; ++k) {
      const VertexId v = tris[i + k];
      if (v >= nv || ctx.freedom[v] != Freedom::Free) continue;
      on_surface[v] = 1;
      // Interface triangles may be listed with either orientation: align with the sum so far.
      const double s = geom::dot(normal[v], area) < 0 ? -1 : 1;
      normal[v] = geom::add(normal[v], geom::scale(area, s));
    }
  }
  std::vector<std::uint8_t> flat(nv, 1);
  for (VertexId v = 0; v < nv; ++v) {
    if (!on_surface[v]) continue;
    normal[v] = snap_axis(unit(normal[v]));
    if (normal[v] == Vec3{0, 0, 0}) flat[v] = 0;
  }
  for (std::size_t i = 0; i + 2 < tris.size(); i += 3) {
    for (int k = 0; k < 3; ++k) {
      const VertexId v = tris[i + k];
      if (v >= nv || !on_surface[v] || !flat[v]) continue;
      const double* p = mesh.point(v);
      for (int j = 0; j < 3; ++j) {
        const double* q = mesh.point(tris[i + j]);
        const Vec3 d = geom::sub(q, p);
        const double off = std::abs(geom::dot(d, normal[v]));
        const double scale = std::max(magnitude(p), magnitude(q));
        if (off > kFlatTolerance * geom::norm(d) + 64 * 0x1p-53 * scale) flat[v] = 0;
      }
    }
  }
  for (VertexId v = 0; v < nv; ++v) {
    if (!on_surface[v]) continue;
    if (flat[v]) {
      ctx.freedom[v] = Freedom::Facet;
      ctx.axis[v] = normal[v];
    } else {
      ctx.freedom[v] = Freedom::Fixed;
    }
  }
  return ctx;
}

double min_dihedral(const double* a, const double* b, const double* c, const double* d) {
  if (geom::orient3d(a, b, c, d) != Sign::Positive) return 0;
  return geom::tet_min_dihedral(a, b, c, d);
}

double min_dihedral(const TetMesh& mesh, TetId t) {
  if (mesh.is_ghost(t)) return 0;
  return min_dihedral(mesh.point(mesh.vertex(t, 0)), mesh.point(mesh.vertex(t, 1)),
                      mesh.point(mesh.vertex(t, 2)), mesh.point(mesh.vertex(t, 3)));
}

void grow_face_marker(Context& ctx) {
  ctx.face_marker().resize(4 * ctx.mesh().num_tet_slots(), kNoFaceMarker);
}

void kill_tet(Context& ctx, TetId t) {
  ctx.mesh().delete_tet(t);
  ctx.forget_angle(t);
  grow_face_marker(ctx);
  for (int f = 0; f < 4; ++f) ctx.face_marker()[4 * std::size_t(t) + f] = kNoFaceMarker;
}

}  // namespace delmesh::improve_detail
