#pragma once
/// \file
/// Private helpers shared by constructions.cpp and measures.cpp: the edge vectors of a triangle
/// or tetrahedron relative to its best-conditioned vertex, computed once, so that every measure
/// and construction of a simplex is evaluated the same way (and `tet_quality` agrees bit for bit
/// with the individual functions).

#include <cmath>

#include "delmesh/geom/constructions.hpp"

namespace delmesh::geom::detail {

inline constexpr double kRadToDeg = 57.295779513082320876798;  // 180 / pi

/// A triangle abc seen from the vertex opposite its longest edge, in cyclic order, so that
/// u x v = (b - a) x (c - a) in exact arithmetic.
struct TriangleFrame {
  const double* origin;
  Vec3 u, v;
};

inline TriangleFrame triangle_frame(const double* a, const double* b, const double* c) {
  const Vec3 ab = sub(b, a), bc = sub(c, b), ca = sub(a, c);
  const double lab = norm2(ab), lbc = norm2(bc), lca = norm2(ca);
  // Origin opposite the longest edge: smallest |u||v|, hence smallest 1/sin(angle).
  // The reversed edges are recomputed rather than negated (same values: rounding is symmetric)
  // so that no negation is folded into mixed add/sub lanes, which GCC's SLP vectorizer turns
  // into fused vfmaddsub even under -ffp-contract=off; results stay identical in every caller.
  if (lab >= lbc && lab >= lca) return {c, ca, sub(b, c)};  // c: (a-c, b-c)
  if (lbc >= lca) return {a, ab, sub(c, a)};                 // a: (b-a, c-a)
  return {b, bc, sub(a, b)};                                 // b: (c-b, a-b)
}

/// A tetrahedron: its six edge vectors (kTetEdges order: 01 02 03 12 13 23), their squared
/// lengths, and the three edges (u, v, w) from the vertex with the smallest product of incident
/// edge lengths, listed so that (origin, u, v, w) is an even permutation of (0, 1, 2, 3):
/// det(u, v, w) = det(p1 - p0, p2 - p0, p3 - p0) in exact arithmetic.
struct TetFrame {
  const double* p[4];
  Vec3 e[6];
  double l2[6];
  int origin;
  Vec3 u, v, w;
  Vec3 vw, wu, uv;  ///< v x w, w x u, u x v
  double det;       ///< u · (v x w) = 6 V
};

inline TetFrame tet_frame(const double* a, const double* b, const double* c, const double* d) {
  TetFrame f;
  f.p[0] = a;
  f.p[1] = b;
  f.p[2] = c;
  f.p[3] = d;
  f.e[0] = sub(b, a);
  f.e[1] = sub(c, a);
  f.e[2] = sub(d, a);
  f.e[3] = sub(c, b);
  f.e[4] = sub(d, b);
  f.e[5] = sub(d, c);
  for (int i = 0; i < 6; ++i) f.l2[i] = norm2(f.e[i]);
  const double* l = f.l2;
  const double q[4] = {l[0] * l[1] * l[2], l[0] * l[3] * l[4], l[1] * l[3] * l[5],
                       l[2] * l[4] * l[5]};
  int o = 0;
  for (int i = 1; i < 4; ++i)
    if (q[i] < q[o]) o = i;
  f.origin = o;
  // Edges recomputed from the points, not negated: see triangle_frame.
  static constexpr int kPerm[4][4] = {{0, 1, 2, 3}, {1, 2, 0, 3}, {2, 0, 1, 3}, {3, 0, 2, 1}};
  const double* po = f.p[kPerm[o][0]];
  f.u = sub(f.p[kPerm[o][1]], po);
  f.v = sub(f.p[kPerm[o][2]], po);
  f.w = sub(f.p[kPerm[o][3]], po);
  f.vw = cross(f.v, f.w);
  f.wu = cross(f.w, f.u);
  f.uv = cross(f.u, f.v);
  f.det = dot(f.u, f.vw);
  return f;
}

/// Circumcenter offset from the origin vertex: N / (2 det).
inline Vec3 tet_circumcenter_offset(const TetFrame& f) {
  const double lu = norm2(f.u), lv = norm2(f.v), lw = norm2(f.w);
  const double d2 = 2.0 * f.det;
  Vec3 n;
  for (int k = 0; k < 3; ++k) n[k] = (lu * f.vw[k] + lv * f.wu[k] + lw * f.uv[k]) / d2;
  return n;
}

inline double tet_circumradius_of(const TetFrame& f) {
  if (f.det == 0) return HUGE_VAL;
  return norm(tet_circumcenter_offset(f));
}

/// Outward face normals (for a positively oriented tet) with length twice the face area;
/// face i is opposite vertex i. Faces 1-3 from vertex 0's edges, face 0 from vertex 1's.
inline void tet_face_normals(const TetFrame& f, Vec3 n[4]) {
  n[0] = cross(f.e[3], f.e[4]);  // (p2-p1) x (p3-p1)
  n[1] = cross(f.e[2], f.e[1]);  // (p3-p0) x (p2-p0)
  n[2] = cross(f.e[0], f.e[2]);  // (p1-p0) x (p3-p0)
  n[3] = cross(f.e[1], f.e[0]);  // (p2-p0) x (p1-p0)
}

inline double tet_inradius_of(const TetFrame& f, const double nl[4]) {
  const double s = nl[0] + nl[1] + nl[2] + nl[3];
  if (s == 0) return 0;
  return std::fabs(f.det) / s;
}

}  // namespace delmesh::geom::detail
