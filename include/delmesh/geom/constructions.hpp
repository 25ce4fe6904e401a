#pragma once
/// \file
/// Geometric constructions in plain double arithmetic: circumcenters and circumradii of
/// triangles (2D and 3D) and tetrahedra, diametral spheres of segments and triangles, the
/// inscribed sphere of a tetrahedron.
///
/// Unlike the predicates (predicates.hpp) these are not exact; they are computed so that their
/// error is proportional to the conditioning of the simplex and not to the magnitude of the
/// coordinates: every construction works with edge vectors relative to one vertex (the offsets
/// are exact up to one rounding) and adds that vertex back last. The vertex is chosen to
/// minimise cancellation (see each function). The edge vectors are first multiplied by a power
/// of two that brings the longest to length ~1 (exact), so nothing overflows or underflows at
/// any input scale (the tests run at 2^-900 ... 2^900) and scaling the input by 2^k scales
/// every result by exactly 2^k (volumes 2^3k, areas 2^2k; angles and ratios unchanged).
///
/// API: points are `const double*` (three consecutive doubles; two for the 2D functions) —
/// exactly what `TetMesh::point(v)` returns — or `Vec3`/`Vec2` (std::array) through the inline
/// overloads at the end of this header. Results are `Vec3`/`Vec2`/`Sphere` values.
///
/// Error bounds. Write u = 2^-53 (unit roundoff of double) and, for a simplex with the origin
/// vertex o and edge vectors e_1..e_k from o, the conditioning
///
///     kappa = |e_1| ... |e_k| / vol_k(e_1, ..., e_k)
///
/// (vol_k = |det| for a tet, |e_1 x e_2| for a triangle), i.e. kappa = 1 / sin(angle at o) for a
/// triangle, kappa = sqrt(2) for the regular tetrahedron, kappa >= 1 always (Hadamard) and
/// kappa -> infinity as the simplex flattens (slivers, caps, wedges; near-collinear triangles).
/// To first order in u,
///
///     |c - c_exact| <= K * u * kappa * R + u * |c|,     |R - R_exact| <= K * u * kappa * R,
///
/// with K = 64 for the tetrahedron and the triangles (a first-order count of the roundings in
/// the formulas below, input differences included, gives K of about 50; the randomised tests in
/// tests/geom/constructions_test.cpp check the bound against GMP rational results on uniform,
/// needle, cap, sliver, near-flat and far-from-origin simplices with kappa up to 1e12, and
/// observe at most 6.4). `tet_conditioning` / `triangle_conditioning` return the kappa of
/// the vertex each construction uses, so callers can bound their own error. The choice of origin
/// is the vertex whose incident edges have the smallest length product (for a triangle: the
/// vertex opposite the longest edge), which minimises kappa because the volume is the same for
/// every choice.
///
/// Degenerate input (zero computed denominator) gives non-finite centre components and a
/// radius of +inf; callers that can meet flat simplices test orientation first (exact
/// orient3d / orient2d).

#include <array>
#include <cmath>

namespace delmesh::geom {

using Vec3 = std::array<double, 3>;
using Vec2 = std::array<double, 2>;

/// A sphere: centre and radius (the 2D functions return Vec2 centres and plain radii).
struct Sphere {
  Vec3 center{};
  double radius = 0;
};

// --- small vector helpers (inline; used across the geometry code) ------------------------------

inline Vec3 sub(const double* a, const double* b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec3 add(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
inline Vec3 scale(const Vec3& a, double s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm2(const Vec3& a) {
  return dot(a, a);
}
inline double norm(const Vec3& a) {
  return std::sqrt(norm2(a));
}
inline double distance(const double* a, const double* b) {
  return norm(sub(a, b));
}

// --- segments ----------------------------------------------------------------------------------

/// Midpoint of segment ab as a/2 + b/2 per coordinate: one rounding (halving is exact except
/// for subnormals), no overflow, symmetric in a and b, inside ab's bounding box.
Vec3 midpoint(const double* a, const double* b);

/// Diametral sphere of segment ab: centre the midpoint, radius |ab|/2. A point p encroaches
/// upon ab when it lies strictly inside (Shewchuk 1998, "Tetrahedral mesh generation by
/// Delaunay refinement"); the exact test is the sign of (a - p)·(b - p) < 0.
Sphere diametral_sphere(const double* a, const double* b);

// --- triangles ---------------------------------------------------------------------------------

/// Circumcenter of triangle abc in 3D (the centre of its circumcircle, in its plane):
///   o + ((|u|^2 v - |v|^2 u) x n) / (2 |n|^2),   u, v = edges from o,  n = u x v,
/// with o the vertex opposite the longest edge. Error bound: see the file comment.
Vec3 triangle_circumcenter(const double* a, const double* b, const double* c);
/// Circumradius of triangle abc in 3D (= |abc-circumcenter - a| without the final rounding).
double triangle_circumradius(const double* a, const double* b, const double* c);

/// Diametral sphere of triangle abc: the smallest sphere through a, b and c, i.e. centred at
/// the circumcenter of the triangle with the circumradius (the *equatorial* sphere of
/// Shewchuk 1998, used for subfacet encroachment; it is not the minimal enclosing sphere of an
/// obtuse triangle, on purpose).
Sphere diametral_sphere(const double* a, const double* b, const double* c);

/// 2D circumcenter of triangle abc (points are two doubles):
///   o + (v_y |u|^2 - u_y |v|^2,  u_x |v|^2 - v_x |u|^2) / (2 (u_x v_y - u_y v_x)).
Vec2 triangle_circumcenter_2d(const double* a, const double* b, const double* c);
double triangle_circumradius_2d(const double* a, const double* b, const double* c);

/// kappa = |u||v| / |u x v| = 1/sin(angle) at the vertex the triangle constructions use (the
/// one opposite the longest edge). >= 1, +inf for a degenerate triangle.
double triangle_conditioning(const double* a, const double* b, const double* c);

// --- tetrahedra --------------------------------------------------------------------------------

/// Circumcenter of tetrahedron abcd:
///   o + (|u|^2 (v x w) + |v|^2 (w x u) + |w|^2 (u x v)) / (2 u·(v x w)),
/// u, v, w = edges from the origin vertex o, chosen as the vertex with the smallest product of
/// incident edge lengths. Invariant under permutations of a, b, c, d up to rounding; independent
/// of orientation. Error bound: see the file comment.
Vec3 tet_circumcenter(const double* a, const double* b, const double* c, const double* d);
double tet_circumradius(const double* a, const double* b, const double* c, const double* d);
Sphere tet_circumsphere(const double* a, const double* b, const double* c, const double* d);

/// Inscribed sphere: radius r = 3V / (A_0 + A_1 + A_2 + A_3) and centre
/// (A_0 a + A_1 b + A_2 c + A_3 d) / sum A, where A_i is the area of the face opposite vertex i
/// (computed relative to a, so the centre is a + sum_i A_i (p_i - a) / sum A).
/// For an inverted tet the radius is |r| (orientation-independent).
Sphere tet_insphere(const double* a, const double* b, const double* c, const double* d);
double tet_inradius(const double* a, const double* b, const double* c, const double* d);

/// kappa = |u||v||w| / |u·(v x w)| of the vertex the tet constructions use (the minimum over the
/// four vertices). sqrt(2) for the regular tet, >= 1, +inf for a flat tet.
double tet_conditioning(const double* a, const double* b, const double* c, const double* d);

// --- Vec3 / Vec2 overloads ---------------------------------------------------------------------

inline Vec3 midpoint(const Vec3& a, const Vec3& b) {
  return midpoint(a.data(), b.data());
}
inline Sphere diametral_sphere(const Vec3& a, const Vec3& b) {
  return diametral_sphere(a.data(), b.data());
}
inline Vec3 triangle_circumcenter(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_circumcenter(a.data(), b.data(), c.data());
}
inline double triangle_circumradius(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_circumradius(a.data(), b.data(), c.data());
}
inline Sphere diametral_sphere(const Vec3& a, const Vec3& b, const Vec3& c) {
  return diametral_sphere(a.data(), b.data(), c.data());
}
inline Vec2 triangle_circumcenter_2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  return triangle_circumcenter_2d(a.data(), b.data(), c.data());
}
inline double triangle_circumradius_2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  return triangle_circumradius_2d(a.data(), b.data(), c.data());
}
inline double triangle_conditioning(const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangle_conditioning(a.data(), b.data(), c.data());
}
inline Vec3 tet_circumcenter(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_circumcenter(a.data(), b.data(), c.data(), d.data());
}
inline double tet_circumradius(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_circumradius(a.data(), b.data(), c.data(), d.data());
}
inline Sphere tet_circumsphere(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_circumsphere(a.data(), b.data(), c.data(), d.data());
}
inline Sphere tet_insphere(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_insphere(a.data(), b.data(), c.data(), d.data());
}
inline double tet_inradius(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_inradius(a.data(), b.data(), c.data(), d.data());
}
inline double tet_conditioning(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return tet_conditioning(a.data(), b.data(), c.data(), d.data());
}

}  // namespace delmesh::geom
