#pragma once
/// \file
/// Private helpers shared by constructions.cpp and measures.cpp: the edge vectors of a triangle
/// or tetrahedron relative to its best-conditioned vertex, computed once, so that every measure
/// and construction of a simplex is evaluated the same way (and `tet_quality` agrees bit for bit
/// with the individual functions).

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "delmesh/geom/constructions.hpp"

namespace delmesh::geom::detail {

inline constexpr double kRadToDeg = 57.295779513082320876798;  // 180 / pi

/// A power of two s with s * m in [1, 4) for m > 0 (s = 2^1023 for m = 0 or subnormal m).
/// Multiplying edge vectors by s is exact, so every construction and measure is evaluated on
/// edges of length about 1: polynomials of degree 4 (circumcenter numerators) neither overflow
/// nor underflow whatever the scale of the input, and f(2^k x) = 2^k f(x) holds bit for bit.
inline double pow2_scale_for(double m) {
  const auto bits = std::bit_cast<std::uint64_t>(m);
  auto biased = static_cast<std::int64_t>((bits >> 52) & 0x7ff);  // m = 2^(biased-1023) * 1.f
  if (biased > 2045) biased = 2045;                               // keep s normal (s >= 2^-1022)
  return std::bit_cast<double>(static_cast<std::uint64_t>(2046 - biased) << 52);
}

inline double max_abs(const Vec3& a) {
  return std::max({std::fabs(a[0]), std::fabs(a[1]), std::fabs(a[2])});
}

inline Vec3 scaled_sub(const double* a, const double* b, double s) {
  return {(a[0] - b[0]) * s, (a[1] - b[1]) * s, (a[2] - b[2]) * s};
}

/// A triangle abc seen from the vertex opposite its longest edge, in cyclic order, so that
/// u x v = (b - a) x (c - a) * scale^2 in exact arithmetic. u and v are scaled by the power of
/// two `scale` (pow2_scale_for); `inv_scale` = 1/scale undoes it exactly.
struct TriangleFrame {
  const double* origin;
  Vec3 u, v;
  double scale, inv_scale;
};

inline TriangleFrame triangle_frame(const double* a, const double* b, const double* c) {
  Vec3 ab = sub(b, a), bc = sub(c, b), ca = sub(a, c);
  const double s = pow2_scale_for(std::max({max_abs(ab), max_abs(bc), max_abs(ca)}));
  ab = scale(ab, s), bc = scale(bc, s), ca = scale(ca, s);
  const double lab = norm2(ab), lbc = norm2(bc), lca = norm2(ca);
  // Origin opposite the longest edge: smallest |u||v|, hence smallest 1/sin(angle).
  // The reversed edges are recomputed rather than negated (same values: rounding is symmetric)
  // so that no negation is folded into mixed add/sub lanes, which GCC's SLP vectorizer turns
  // into fused vfmaddsub even under -ffp-contract=off; results stay identical in every caller.
  TriangleFrame f;
  f.scale = s;
  f.inv_scale = 1.0 / s;
  if (lab >= lbc && lab >= lca) {  // c: (a-c, b-c)
    f.origin = c, f.u = ca, f.v = scaled_sub(b, c, s);
  } else if (lbc >= lca) {  // a: (b-a, c-a)
    f.origin = a, f.u = ab, f.v = scaled_sub(c, a, s);
  } else {  // b: (c-b, a-b)
    f.origin = b, f.u = bc, f.v = scaled_sub(a, b, s);
  }
  return f;
}

/// A tetrahedron: its six edge vectors (kTetEdges order: 01 02 03 12 13 23) and their squared
/// lengths, all scaled by the power of two `scale` (pow2_scale_for); the three edges (u, v, w)
/// from the vertex with the smallest product of incident edge lengths, listed so that
/// (origin, u, v, w) is an even permutation of (0, 1, 2, 3):
/// det(u, v, w) = det(p1 - p0, p2 - p0, p3 - p0) * scale^3 in exact arithmetic.
struct TetFrame {
  const double* p[4];
  Vec3 e[6];
  double l2[6];
  int origin;
  Vec3 u, v, w;
  Vec3 vw, wu, uv;  ///< v x w, w x u, u x v
  double det;       ///< u · (v x w) = 6 V scale^3
  double scale, inv_scale;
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
  double m = 0;
  for (int i = 0; i < 6; ++i) m = std::max(m, max_abs(f.e[i]));
  const double s = pow2_scale_for(m);
  f.scale = s;
  f.inv_scale = 1.0 / s;
  for (int i = 0; i < 6; ++i) {
    f.e[i] = scale(f.e[i], s);
    f.l2[i] = norm2(f.e[i]);
  }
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
  f.u = scaled_sub(f.p[kPerm[o][1]], po, s);
  f.v = scaled_sub(f.p[kPerm[o][2]], po, s);
  f.w = scaled_sub(f.p[kPerm[o][3]], po, s);
  f.vw = cross(f.v, f.w);
  f.wu = cross(f.w, f.u);
  f.uv = cross(f.u, f.v);
  f.det = dot(f.u, f.vw);
  return f;
}

/// Signed volume in input units (inf or 0 only when the volume itself is not representable).
inline double tet_volume_of(const TetFrame& f) {
  return f.det / 6.0 * f.inv_scale * f.inv_scale * f.inv_scale;
}

/// Circumcenter offset from the origin vertex, in scaled units: N / (2 det).
inline Vec3 tet_circumcenter_offset_scaled(const TetFrame& f) {
  const double lu = norm2(f.u), lv = norm2(f.v), lw = norm2(f.w);
  const double d2 = 2.0 * f.det;
  Vec3 n;
  for (int k = 0; k < 3; ++k) n[k] = (lu * f.vw[k] + lv * f.wu[k] + lw * f.uv[k]) / d2;
  return n;
}

/// Circumcenter in input units.
inline Vec3 tet_circumcenter_of(const TetFrame& f) {
  const Vec3 n = tet_circumcenter_offset_scaled(f);
  const double* o = f.p[f.origin];
  return {o[0] + n[0] * f.inv_scale, o[1] + n[1] * f.inv_scale, o[2] + n[2] * f.inv_scale};
}

/// Circumradius in input units; +inf for a flat tet.
inline double tet_circumradius_of(const TetFrame& f) {
  if (f.det == 0) return HUGE_VAL;
  return norm(tet_circumcenter_offset_scaled(f)) * f.inv_scale;
}

/// Outward face normals (for a positively oriented tet) with length twice the face area (in
/// scaled units: times scale^2); face i is opposite vertex i. Faces 1-3 from vertex 0's edges, face
/// 0 from vertex 1's.
inline void tet_face_normals(const TetFrame& f, Vec3 n[4]) {
  n[0] = cross(f.e[3], f.e[4]);  // (p2-p1) x (p3-p1)
  n[1] = cross(f.e[2], f.e[1]);  // (p3-p0) x (p2-p0)
  n[2] = cross(f.e[0], f.e[2]);  // (p1-p0) x (p3-p0)
  n[3] = cross(f.e[1], f.e[0]);  // (p2-p0) x (p1-p0)
}

/// Inradius in input units from the scaled normal lengths nl.
inline double tet_inradius_of(const TetFrame& f, const double nl[4]) {
  const double s = nl[0] + nl[1] + nl[2] + nl[3];
  if (s == 0) return 0;
  return std::fabs(f.det) / s * f.inv_scale;
}

}  // namespace delmesh::geom::detail
