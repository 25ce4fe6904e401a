#pragma once
/// \file
/// Exact geometric predicates on double coordinates.
///
/// Every predicate evaluates the sign of a polynomial in the input coordinates exactly:
/// a semi-static floating-point filter with a proven error bound decides almost all calls; the
/// rest go to an exact stage: integer arithmetic (128 bits or several 64-bit limbs) when the
/// coordinate differences are exact and span a narrow integer range, else floating-point
/// expansions (two-sum, two-product via FMA; Shewchuk 1997, "Adaptive precision floating-point
/// arithmetic and fast robust geometric predicates"). The `_sos` variants add Simulation of
/// Simplicity (Edelsbrunner & Mücke 1990): ties are broken by a symbolic perturbation ordered by
/// the caller's point indices, so every algorithm in the project makes the same decision on the
/// same points.
///
/// Sign conventions (right-handed coordinates):
///   orient2d(a,b,c)      > 0  iff a,b,c are counterclockwise;   = det[b-a; c-a]
///   incircle(a,b,c,d)    > 0  iff d is strictly inside the circle through a,b,c, when
///                              orient2d(a,b,c) > 0 (the sign flips with that orientation)
///   orient3d(a,b,c,d)    > 0  iff det[b-a; c-a; d-a] > 0, i.e. d lies on the side of the plane
///                              abc towards which (b-a)x(c-a) points; six times the signed volume
///   insphere(a,b,c,d,e)  > 0  iff e is strictly inside the sphere through a,b,c,d, when
///                              orient3d(a,b,c,d) > 0 (the sign flips with that orientation)
///
/// Input range: for coordinates that are 0 or of magnitude in [kMinNonzeroCoordinate,
/// kMaxCoordinate] (check with `coordinate_in_range`), every predicate is exact. Outside it,
/// products in the filter or the exact stage may underflow or overflow and the sign may be wrong
/// (never undefined behaviour; NaN or infinite inputs give an arbitrary sign, often Zero).
/// Derivations in docs/predicates.md.
///
/// The filters are inline so that a caller's loop pays only for the floating-point determinant,
/// a few absolute values and one comparison; the exact stage (`detail::*_exact`) is out of line.

#include <cmath>
#include <cstdint>

#include "delmesh/geom/sign.hpp"

namespace delmesh::geom {

/// Largest coordinate magnitude for which every predicate is exact: 2^200.
/// Derivation (docs/predicates.md §3): the largest polynomial, insphere in difference form, has
/// degree 5 and 72 monomials of magnitude <= (2^(k+1))^5 for |coordinates| <= 2^k; every
/// expansion component is bounded by the sum of the monomials it represents, which must stay
/// below 2^1024: 72 * 2^(5k+5) < 2^(5k+12) <= 2^1023 gives k <= 202. 2^200 keeps margin.
inline constexpr double kMaxCoordinate = 0x1p+200;

/// Smallest non-zero coordinate magnitude for which every predicate is exact: 2^-160.
/// Derivation (docs/predicates.md §3): a double x with |x| >= 2^-m is an integer multiple of
/// g = 2^(-m-52), and so is every difference of such doubles. A monomial of degree 5 is then a
/// multiple of g^5; two-product's error term (and every expansion component) is exact as long as
/// g^5 >= 2^-1074 (the smallest subnormal): 5 (m + 52) <= 1074 gives m <= 162. 2^-160 keeps margin.
inline constexpr double kMinNonzeroCoordinate = 0x1p-160;

/// True iff `x` is 0 or kMinNonzeroCoordinate <= |x| <= kMaxCoordinate (false for NaN and inf).
/// Readers call this to reject inputs for which the predicates could return a wrong sign.
constexpr bool coordinate_in_range(double x) {
  const double m = x < 0 ? -x : x;
  return x == 0 || (m >= kMinNonzeroCoordinate && m <= kMaxCoordinate);
}

/// The four exact predicates (defined inline below: filter, then the out-of-line exact stage).
inline Sign orient2d(const double* a, const double* b, const double* c);
inline Sign incircle(const double* a, const double* b, const double* c, const double* d);
inline Sign orient3d(const double* a, const double* b, const double* c, const double* d);
inline Sign insphere(const double* a, const double* b, const double* c, const double* d,
                     const double* e);

/// Symbolically perturbed variants. Indices must be pairwise distinct; they order the
/// perturbation. The result equals the exact sign whenever that is non-zero, never is Zero for
/// points with distinct coordinates (insphere_sos/incircle_sos: for a non-degenerate
/// tetrahedron/triangle abcd/abc), and changes sign under odd permutations of (point, index) pairs.
///
/// Perturbation (derived in docs/predicates.md §4): a lower index means a larger perturbation.
/// orient2d_sos/orient3d_sos perturb every coordinate (Edelsbrunner & Mücke 1990) and are never
/// Zero, even for coincident points. incircle_sos/insphere_sos perturb only the lifted coordinate
/// |p|^2 of each point (the perturbed points are a regular triangulation's weighted points); they
/// return Zero only when all four (five) points are collinear (coplanar).
Sign orient2d_sos(const double* a, const double* b, const double* c, std::uint64_t ia,
                  std::uint64_t ib, std::uint64_t ic);
Sign incircle_sos(const double* a, const double* b, const double* c, const double* d,
                  std::uint64_t ia, std::uint64_t ib, std::uint64_t ic, std::uint64_t id);
Sign orient3d_sos(const double* a, const double* b, const double* c, const double* d,
                  std::uint64_t ia, std::uint64_t ib, std::uint64_t ic, std::uint64_t id);
Sign insphere_sos(const double* a, const double* b, const double* c, const double* d,
                  const double* e, std::uint64_t ia, std::uint64_t ib, std::uint64_t ic,
                  std::uint64_t id, std::uint64_t ie);

/// Plain floating-point values of the four determinants, with the same formulas (and the same
/// sign conventions) as the filters. No guarantee on the sign: for measures and benchmarks.
double orient2d_value(const double* a, const double* b, const double* c);
double incircle_value(const double* a, const double* b, const double* c, const double* d);
double orient3d_value(const double* a, const double* b, const double* c, const double* d);
double insphere_value(const double* a, const double* b, const double* c, const double* d,
                      const double* e);

namespace detail {

/// Exact stages, called when the filter cannot decide. Exact for coordinates in range.
Sign orient2d_exact(const double* a, const double* b, const double* c);
Sign incircle_exact(const double* a, const double* b, const double* c, const double* d);
Sign orient3d_exact(const double* a, const double* b, const double* c, const double* d);
Sign insphere_exact(const double* a, const double* b, const double* c, const double* d,
                    const double* e);

/// insphere_sos without insphere's floating-point filter, for callers whose own filter has just
/// failed on these points (the Delaunay kernel): the same result.
Sign insphere_sos_exact(const double* a, const double* b, const double* c, const double* d,
                        const double* e, std::uint64_t ia, std::uint64_t ib, std::uint64_t ic,
                        std::uint64_t id, std::uint64_t ie);
/// The symbolic tie-break of insphere_sos, for points whose insphere is exactly zero.
Sign insphere_sos_tie(const double* a, const double* b, const double* c, const double* d,
                      const double* e, std::uint64_t ia, std::uint64_t ib, std::uint64_t ic,
                      std::uint64_t id, std::uint64_t ie);

/// Unit roundoff of double, u = 2^-53.
inline constexpr double kUnitRoundoff = 0x1p-53;

/// Filter constants. With the differences rounded, a value of degree n computed with at most k
/// roundings on the path of each monomial differs from the exact one by at most
/// gamma_k * (sum of |monomials|) (Higham, "Accuracy and stability of numerical algorithms",
/// Lemma 3.1; gamma_k = k u / (1 - k u)). The sum of |monomials| is bounded by T times the product
/// of the per-axis maxima of the computed |differences| (over (1-u)^n, since those are rounded).
/// Each constant is T k u times (1 + 2^-40); the factor covers gamma_k / (k u), (1-u)^-n, the
/// rounding of the bound's own products (1+u)^n, and (insphere) the absolute errors of
/// underflowing products, which the check below keeps under 2^-60 of the bound.
/// docs/predicates.md §2.
///
/// orient2d: px*qy - py*qx, T = 2 monomials, k = 4 (2 differences, product, subtraction).
inline constexpr double kOrient2dBound = 8.0 * kUnitRoundoff * (1.0 + 0x1p-40);
/// orient3d: p . (q x r), T = 6, k = 8 (3 differences, product, subtraction, product, 2 sums).
inline constexpr double kOrient3dBound = 48.0 * kUnitRoundoff * (1.0 + 0x1p-40);
/// incircle: sum of 3 lifts times 2x2 minors; T = 12 monomials bounded by M^2 mx my (M the
/// largest per-axis maximum), k = 11 (4 differences, lift 2, minor 2, product, 2 sums).
inline constexpr double kIncircleBound = 132.0 * kUnitRoundoff * (1.0 + 0x1p-40);
/// insphere: sum of 4 lifts times 3x3 minors; T = 72 monomials bounded by M^2 mx my mz,
/// k = 16 (5 differences, lift 3, minor 5, product, 2 sums).
inline constexpr double kInsphereBound = 1152.0 * kUnitRoundoff * (1.0 + 0x1p-40);

/// Underflow and overflow. For coordinates in range every non-zero difference is a multiple of
/// g = 2^-212, so every non-zero value of degree j <= 4 computed by the filters (products, minors,
/// lifts) has magnitude >= g^j >= 2^-848, and no value exceeds 2^1012: the relative error model
/// above holds without underflow or overflow terms, and orient2d/orient3d/incircle need no range
/// test. insphere's degree-5 products can be as small as g^5 = 2^-1060 (subnormal), so its filter
/// also requires every per-axis maximum to be >= 2^-192: then the bound is >= 2^-1002 and the
/// absolute errors of underflowing products stay under 2^-60 of it. docs/predicates.md §2.
inline constexpr double kInsphereLo = 0x1p-192;

inline double max2(double x, double y) {
  return x > y ? x : y;
}
inline double min2(double x, double y) {
  return x < y ? x : y;
}
inline double max3(double x, double y, double z) {
  const double m = x > y ? x : y;
  return m > z ? m : z;
}
inline double min3(double x, double y, double z) {
  const double m = x < y ? x : y;
  return m < z ? m : z;
}
inline double max4(double x, double y, double z, double w) {
  const double m = x > y ? x : y;
  const double n = z > w ? z : w;
  return m > n ? m : n;
}

}  // namespace detail

inline Sign orient2d(const double* a, const double* b, const double* c) {
  const double px = b[0] - a[0], py = b[1] - a[1];
  const double qx = c[0] - a[0], qy = c[1] - a[1];
  const double det = px * qy - py * qx;
  const double mx = detail::max2(std::fabs(px), std::fabs(qx));
  const double my = detail::max2(std::fabs(py), std::fabs(qy));
  const double bound = detail::kOrient2dBound * mx * my;
  // Branch-free sign, so that random signs cost no misprediction; the one branch left (decided
  // or not) is almost always taken the same way.
  const int sign = static_cast<int>(det > bound) - static_cast<int>(det < -bound);
  if (sign != 0) return static_cast<Sign>(sign);
  return detail::orient2d_exact(a, b, c);
}

inline Sign orient3d(const double* a, const double* b, const double* c, const double* d) {
  const double px = b[0] - a[0], py = b[1] - a[1], pz = b[2] - a[2];
  const double qx = c[0] - a[0], qy = c[1] - a[1], qz = c[2] - a[2];
  const double rx = d[0] - a[0], ry = d[1] - a[1], rz = d[2] - a[2];
  const double mxy = qx * ry - qy * rx;
  const double mxz = qx * rz - qz * rx;
  const double myz = qy * rz - qz * ry;
  const double det = (px * myz - py * mxz) + pz * mxy;
  const double mx = detail::max3(std::fabs(px), std::fabs(qx), std::fabs(rx));
  const double my = detail::max3(std::fabs(py), std::fabs(qy), std::fabs(ry));
  const double mz = detail::max3(std::fabs(pz), std::fabs(qz), std::fabs(rz));
  const double bound = detail::kOrient3dBound * mx * my * mz;
  const int sign = static_cast<int>(det > bound) - static_cast<int>(det < -bound);
  if (sign != 0) return static_cast<Sign>(sign);
  return detail::orient3d_exact(a, b, c, d);
}

inline Sign incircle(const double* a, const double* b, const double* c, const double* d) {
  const double px = a[0] - d[0], py = a[1] - d[1];
  const double qx = b[0] - d[0], qy = b[1] - d[1];
  const double rx = c[0] - d[0], ry = c[1] - d[1];
  const double lp = px * px + py * py;
  const double lq = qx * qx + qy * qy;
  const double lr = rx * rx + ry * ry;
  const double mqr = qx * ry - qy * rx;
  const double mpr = px * ry - py * rx;
  const double mpq = px * qy - py * qx;
  const double det = (lp * mqr - lq * mpr) + lr * mpq;
  const double mx = detail::max3(std::fabs(px), std::fabs(qx), std::fabs(rx));
  const double my = detail::max3(std::fabs(py), std::fabs(qy), std::fabs(ry));
  const double m = detail::max2(mx, my);
  const double bound = detail::kIncircleBound * mx * my * m * m;
  const int sign = static_cast<int>(det > bound) - static_cast<int>(det < -bound);
  if (sign != 0) return static_cast<Sign>(sign);
  return detail::incircle_exact(a, b, c, d);
}

inline Sign insphere(const double* a, const double* b, const double* c, const double* d,
                     const double* e) {
  const double px = a[0] - e[0], py = a[1] - e[1], pz = a[2] - e[2];
  const double qx = b[0] - e[0], qy = b[1] - e[1], qz = b[2] - e[2];
  const double rx = c[0] - e[0], ry = c[1] - e[1], rz = c[2] - e[2];
  const double sx = d[0] - e[0], sy = d[1] - e[1], sz = d[2] - e[2];
  // 2x2 minors in (x, y), shared by the four 3x3 minors.
  const double mpq = px * qy - py * qx, mpr = px * ry - py * rx, mps = px * sy - py * sx;
  const double mqr = qx * ry - qy * rx, mqs = qx * sy - qy * sx, mrs = rx * sy - ry * sx;
  // det3(u,v,w) = u_z m(v,w) - v_z m(u,w) + w_z m(u,v).
  const double dqrs = (qz * mrs - rz * mqs) + sz * mqr;
  const double dprs = (pz * mrs - rz * mps) + sz * mpr;
  const double dpqs = (pz * mqs - qz * mps) + sz * mpq;
  const double dpqr = (pz * mqr - qz * mpr) + rz * mpq;
  const double lp = (px * px + py * py) + pz * pz;
  const double lq = (qx * qx + qy * qy) + qz * qz;
  const double lr = (rx * rx + ry * ry) + rz * rz;
  const double ls = (sx * sx + sy * sy) + sz * sz;
  const double det = (lp * dqrs - lq * dprs) + (lr * dpqs - ls * dpqr);
  const double mx = detail::max4(std::fabs(px), std::fabs(qx), std::fabs(rx), std::fabs(sx));
  const double my = detail::max4(std::fabs(py), std::fabs(qy), std::fabs(ry), std::fabs(sy));
  const double mz = detail::max4(std::fabs(pz), std::fabs(qz), std::fabs(rz), std::fabs(sz));
  const double lo = detail::min3(mx, my, mz), m = detail::max3(mx, my, mz);
  if (lo >= detail::kInsphereLo) {
    const double bound = detail::kInsphereBound * mx * my * mz * m * m;
    const int sign = static_cast<int>(det > bound) - static_cast<int>(det < -bound);
    if (sign != 0) return static_cast<Sign>(sign);
  }
  return detail::insphere_exact(a, b, c, d, e);
}

}  // namespace delmesh::geom
