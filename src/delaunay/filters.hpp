#pragma once
/// \file
/// Inline floating-point filters for the two predicates of the Bowyer–Watson kernel.
///
/// The kernel calls orient3d and insphere tens of times per inserted point; an out-of-line call
/// per test costs more than the filter itself. These filters evaluate the determinant in doubles
/// with every coordinate taken relative to the query point p, in two stages:
///
/// 1. Static: one bound for the whole point set (as HXT does; Marot et al. 2018). Every
///    monomial of the permanent (the determinant's expansion with absolute values) is a product
///    of one coordinate difference per axis — times a lift ≤ ex²+ey²+ez² for insphere — and
///    every difference is at most the bounding box extent ex, ey, ez on its axis. So
///    perm ≤ 6·ex·ey·ez (orient3d, 6 monomials) and perm ≤ 24·ex·ey·ez·(ex²+ey²+ez²) (insphere,
///    24 monomials); the factor (1 + 2^-40) covers the rounding of the differences and of
///    evaluating these products.
/// 2. Local: the same bound with the largest coordinate differences of this test in place of
///    the extents: mx = max(|ax - px|, |bx - px|, ...) and so on per axis, perm ≤ 6·mx·my·mz
///    and perm ≤ 24·mx·my·mz·(mx²+my²+mz²). It decides tests among points much closer together
///    than the bounding box (clustered inputs), for a dozen operations instead of the
///    permanent's sixty.
/// 3. Semi-static: the permanent itself, as in Shewchuk 1997 ("Adaptive precision
///    floating-point arithmetic and fast robust geometric predicates", §4.3), with his a-priori
///    bounds `o3derrboundA = (7 + 56ε)ε` and `isperrboundA = (16 + 224ε)ε` times the
///    permanent, ε = 2^-53, for exactly this evaluation order.
///
/// When neither decides the caller goes to the exact predicates of delmesh::geom. The bounds
/// assume no underflow or overflow; a permanent below kMinPermanent is treated as uncertain, as
/// are NaN and infinity (every comparison with them fails).

#include <algorithm>
#include <cmath>

namespace delmesh::detail {

inline constexpr double kEps = 0x1p-53;
inline constexpr double kOrient3dBound = (7.0 + 56.0 * kEps) * kEps;
inline constexpr double kInsphereBound = (16.0 + 224.0 * kEps) * kEps;
/// Below this the rounding of subnormal products is no longer relative: leave it to the exact
/// stage.
inline constexpr double kMinPermanent = 0x1p-900;
inline constexpr double kStaticSlack = 1.0 + 0x1p-40;
/// A static bound that never decides.
inline constexpr double kNoStaticBound = 0x1p+1023;

/// Static error bounds for points whose bounding box has extents ex, ey, ez.
struct StaticBounds {
  double orient3d = kNoStaticBound;
  double insphere = kNoStaticBound;
};
inline StaticBounds static_bounds(double ex, double ey, double ez) {
  StaticBounds b;
  const double o = ex * ey * ez;
  const double i = o * (ex * ex + ey * ey + ez * ez);
  if (o >= kMinPermanent && o < 0x1p+900) b.orient3d = 6.0 * kOrient3dBound * kStaticSlack * o;
  if (i >= kMinPermanent && i < 0x1p+900) b.insphere = 24.0 * kInsphereBound * kStaticSlack * i;
  return b;
}

/// Plain double value of det[a-p; b-p; c-p] = -orient3d(a,b,c,p).
inline double orient3d_det(const double* ad, const double* bd, const double* cd) {
  const double bc = bd[1] * cd[2] - bd[2] * cd[1];
  const double ca = cd[1] * ad[2] - cd[2] * ad[1];
  const double ab = ad[1] * bd[2] - ad[2] * bd[1];
  return ad[0] * bc + bd[0] * ca + cd[0] * ab;
}

/// Local and semi-static stages of orient3d_filter, out of line: they are needed only when the
/// static bound fails (rarely for well-spread points), and keeping their values alive in the
/// fast path costs spills. `det` is orient3d_det(ad, bd, cd).
[[gnu::noinline]] inline int orient3d_semi_static(double det, const double* ad, const double* bd,
                                                  const double* cd) {
  {
    double m[3];
    for (int k = 0; k < 3; ++k)
      m[k] = std::max(std::max(std::fabs(ad[k]), std::fabs(bd[k])), std::fabs(cd[k]));
    const double o = m[0] * m[1] * m[2];
    if (o >= kMinPermanent && o < 0x1p+900) {
      const double local = 6.0 * kOrient3dBound * kStaticSlack * o;
      if (det > local) return -1;
      if (-det > local) return 1;
    }
  }
  const double perm = (std::fabs(bd[1] * cd[2]) + std::fabs(bd[2] * cd[1])) * std::fabs(ad[0]) +
                      (std::fabs(cd[1] * ad[2]) + std::fabs(cd[2] * ad[1])) * std::fabs(bd[0]) +
                      (std::fabs(ad[1] * bd[2]) + std::fabs(ad[2] * bd[1])) * std::fabs(cd[0]);
  const double bound = kOrient3dBound * perm;
  if (!(perm >= kMinPermanent)) return 0;
  if (det > bound) return -1;
  if (-det > bound) return 1;
  return 0;
}

/// Filtered sign of orient3d(a, b, c, p) in delmesh's convention (det[b-a; c-a; p-a]) from the
/// differences a-p, b-p, c-p. Returns +1 / -1 when certain, 0 when the exact stage must decide.
inline int orient3d_filter(const double* ad, const double* bd, const double* cd,
                           double static_bound = kNoStaticBound) {
  // det[a-p; b-p; c-p] = -orient3d(a,b,c,p).
  const double det = orient3d_det(ad, bd, cd);
  if (det > static_bound) return -1;
  if (-det > static_bound) return 1;
  return orient3d_semi_static(det, ad, bd, cd);
}

/// The 4x4 determinant of rows (x, y, z, x²+y²+z²) of a-p ... d-p, expanded along the lift
/// column. It is negative when p is inside the sphere of a positively oriented abcd.
inline double insphere_det(const double* ae, const double* be, const double* ce, const double* de) {
  const double ab = ae[0] * be[1] - be[0] * ae[1], bc = be[0] * ce[1] - ce[0] * be[1];
  const double cd = ce[0] * de[1] - de[0] * ce[1], da = de[0] * ae[1] - ae[0] * de[1];
  const double ac = ae[0] * ce[1] - ce[0] * ae[1], bd = be[0] * de[1] - de[0] * be[1];
  const double abc = ae[2] * bc - be[2] * ac + ce[2] * ab;
  const double bcd = be[2] * cd - ce[2] * bd + de[2] * bc;
  const double cda = ce[2] * da + de[2] * ac + ae[2] * cd;
  const double dab = de[2] * ab + ae[2] * bd + be[2] * da;
  const double alift = ae[0] * ae[0] + ae[1] * ae[1] + ae[2] * ae[2];
  const double blift = be[0] * be[0] + be[1] * be[1] + be[2] * be[2];
  const double clift = ce[0] * ce[0] + ce[1] * ce[1] + ce[2] * ce[2];
  const double dlift = de[0] * de[0] + de[1] * de[1] + de[2] * de[2];
  return (dlift * abc - clift * dab) + (blift * cda - alift * bcd);
}

/// Local and semi-static stages of insphere_filter, out of line for the same reason as
/// orient3d_semi_static. `det` is insphere_det(ae, be, ce, de).
[[gnu::noinline]] inline int insphere_semi_static(double det, const double* ae, const double* be,
                                                  const double* ce, const double* de) {
  {
    double m[3];
    for (int k = 0; k < 3; ++k)
      m[k] = std::max(std::max(std::fabs(ae[k]), std::fabs(be[k])),
                      std::max(std::fabs(ce[k]), std::fabs(de[k])));
    const double i = m[0] * m[1] * m[2] * (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    if (i >= kMinPermanent && i < 0x1p+900) {
      const double local = 24.0 * kInsphereBound * kStaticSlack * i;
      if (det > local) return -1;
      if (-det > local) return 1;
    }
  }
  const double aez = std::fabs(ae[2]), bez = std::fabs(be[2]);
  const double cez = std::fabs(ce[2]), dez = std::fabs(de[2]);
  const double abp = std::fabs(ae[0] * be[1]) + std::fabs(be[0] * ae[1]);
  const double bcp = std::fabs(be[0] * ce[1]) + std::fabs(ce[0] * be[1]);
  const double cdp = std::fabs(ce[0] * de[1]) + std::fabs(de[0] * ce[1]);
  const double dap = std::fabs(de[0] * ae[1]) + std::fabs(ae[0] * de[1]);
  const double acp = std::fabs(ae[0] * ce[1]) + std::fabs(ce[0] * ae[1]);
  const double bdp = std::fabs(be[0] * de[1]) + std::fabs(de[0] * be[1]);
  const double alift = ae[0] * ae[0] + ae[1] * ae[1] + ae[2] * ae[2];
  const double blift = be[0] * be[0] + be[1] * be[1] + be[2] * be[2];
  const double clift = ce[0] * ce[0] + ce[1] * ce[1] + ce[2] * ce[2];
  const double dlift = de[0] * de[0] + de[1] * de[1] + de[2] * de[2];
  const double perm =
      (cdp * bez + bdp * cez + bcp * dez) * alift + (dap * cez + acp * dez + cdp * aez) * blift +
      (abp * dez + bdp * aez + dap * bez) * clift + (bcp * aez + acp * bez + abp * cez) * dlift;
  const double bound = kInsphereBound * perm;
  if (!(perm >= kMinPermanent)) return 0;
  if (det > bound) return -1;
  if (-det > bound) return 1;
  return 0;
}

/// Filtered sign of insphere(a, b, c, d, p) in delmesh's convention (> 0 iff p is inside the
/// sphere of the positively oriented tet abcd) from the differences a-p ... d-p.
/// Returns +1 / -1 when certain, 0 when the exact stage must decide.
inline int insphere_filter(const double* ae, const double* be, const double* ce, const double* de,
                           double static_bound = kNoStaticBound) {
  const double det = insphere_det(ae, be, ce, de);
  if (det > static_bound) return -1;
  if (-det > static_bound) return 1;
  return insphere_semi_static(det, ae, be, ce, de);
}

/// insphere_filter for points a, b, c, d each readable as four doubles (x, y, z and one more,
/// ignored), as the kernel stores them, and query point p (three doubles). The four rows are
/// loaded as one vector each and transposed; the determinant is then evaluated four lanes at a
/// time with exactly the operations of insphere_det, term for term (so the value, and the
/// validity of the error bounds, are the same), where the scalar code spends most of its time
/// on the 12 differences and 4 lifts.
///
///   X, Y, Z = the x, y, z differences of (a, b, c, d) from p, one lane per point
///   M1 = X·rot1(Y) − rot1(X)·Y                 = (ab, bc, cd, da)      2×2 minors
///   M2 = X·rot2(Y) − rot2(X)·Y                 = (ac, bd, −ac, −bd)
///   T  = (Z·rot1(M1) − rot1(Z)·M2) + rot2(Z)·M1 = (abc, bcd, cda, dab)  3×3 minors
///   L  = (X·X + Y·Y) + Z·Z                     = the lifts
///   det = (L3·T0 − L2·T3) + (L1·T2 − L0·T1)
/// with rot1(v) = (v1, v2, v3, v0), rot2(v) = (v2, v3, v0, v1).
inline int insphere_filter_rows(const double* a, const double* b, const double* c, const double* d,
                                const double* p, double static_bound) {
  typedef double v4d __attribute__((vector_size(32)));
  v4d r0, r1, r2, r3;
  __builtin_memcpy(&r0, a, sizeof r0);
  __builtin_memcpy(&r1, b, sizeof r1);
  __builtin_memcpy(&r2, c, sizeof r2);
  __builtin_memcpy(&r3, d, sizeof r3);
  const v4d t0 = __builtin_shufflevector(r0, r1, 0, 4, 2, 6);  // x0 x1 z0 z1
  const v4d t1 = __builtin_shufflevector(r0, r1, 1, 5, 3, 7);  // y0 y1 .  .
  const v4d t2 = __builtin_shufflevector(r2, r3, 0, 4, 2, 6);  // x2 x3 z2 z3
  const v4d t3 = __builtin_shufflevector(r2, r3, 1, 5, 3, 7);  // y2 y3 .  .
  const v4d px = {p[0], p[0], p[0], p[0]};
  const v4d py = {p[1], p[1], p[1], p[1]};
  const v4d pz = {p[2], p[2], p[2], p[2]};
  const v4d X = __builtin_shufflevector(t0, t2, 0, 1, 4, 5) - px;
  const v4d Y = __builtin_shufflevector(t1, t3, 0, 1, 4, 5) - py;
  const v4d Z = __builtin_shufflevector(t0, t2, 2, 3, 6, 7) - pz;
  const v4d X1 = __builtin_shufflevector(X, X, 1, 2, 3, 0);
  const v4d Y1 = __builtin_shufflevector(Y, Y, 1, 2, 3, 0);
  const v4d X2 = __builtin_shufflevector(X, X, 2, 3, 0, 1);
  const v4d Y2 = __builtin_shufflevector(Y, Y, 2, 3, 0, 1);
  const v4d M1 = X * Y1 - X1 * Y;
  const v4d M2 = X * Y2 - X2 * Y;
  const v4d Z1 = __builtin_shufflevector(Z, Z, 1, 2, 3, 0);
  const v4d Z2 = __builtin_shufflevector(Z, Z, 2, 3, 0, 1);
  const v4d M1r = __builtin_shufflevector(M1, M1, 1, 2, 3, 0);
  const v4d T = (Z * M1r - Z1 * M2) + Z2 * M1;
  const v4d L = (X * X + Y * Y) + Z * Z;
  const v4d Q = L * __builtin_shufflevector(T, T, 1, 2, 3, 0);  // L0T1 L1T2 L2T3 L3T0
  const double det = (Q[3] - Q[2]) + (Q[1] - Q[0]);
  if (det > static_bound) [[likely]]
    return -1;
  if (-det > static_bound) [[likely]]
    return 1;
  {
    // The local stage inline (it is the one that decides clustered points; the call costs as
    // much as the test): the same bound as in insphere_semi_static.
    const v4d aX = X < 0 ? -X : X, aY = Y < 0 ? -Y : Y, aZ = Z < 0 ? -Z : Z;
    const double m0 = std::max(std::max(aX[0], aX[1]), std::max(aX[2], aX[3]));
    const double m1 = std::max(std::max(aY[0], aY[1]), std::max(aY[2], aY[3]));
    const double m2 = std::max(std::max(aZ[0], aZ[1]), std::max(aZ[2], aZ[3]));
    const double i = m0 * m1 * m2 * (m0 * m0 + m1 * m1 + m2 * m2);
    if (i >= kMinPermanent && i < 0x1p+900) {
      const double local = 24.0 * kInsphereBound * kStaticSlack * i;
      if (det > local) return -1;
      if (-det > local) return 1;
    }
  }
  const double ae[3] = {X[0], Y[0], Z[0]}, be[3] = {X[1], Y[1], Z[1]};
  const double ce[3] = {X[2], Y[2], Z[2]}, de[3] = {X[3], Y[3], Z[3]};
  return insphere_semi_static(det, ae, be, ce, de);
}

}  // namespace delmesh::detail
