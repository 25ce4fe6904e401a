#pragma once
/// \file
/// Inline floating-point filters for the two predicates of the Bowyer–Watson kernel.
///
/// The kernel calls orient3d and insphere tens of times per inserted point; an out-of-line call
/// per test costs more than the filter itself. These filters evaluate the determinant in doubles
/// with every coordinate taken relative to the query point p, and compare it with Shewchuk's
/// a-priori error bound for exactly this evaluation order (Shewchuk 1997, "Adaptive precision
/// floating-point arithmetic and fast robust geometric predicates", §4.3: the bounds
/// `o3derrboundA = (7 + 56ε)ε` and `isperrboundA = (16 + 224ε)ε` times the permanent, ε = 2^-53).
/// When the sign is uncertain the caller goes to the exact predicates of delmesh::geom.
///
/// The bounds assume no underflow or overflow; a permanent outside [kMinPermanent, kMaxPermanent]
/// is treated as uncertain, as are NaN and infinity (every comparison with them fails).

#include <cmath>

namespace delmesh::detail {

inline constexpr double kEps = 0x1p-53;
inline constexpr double kOrient3dBound = (7.0 + 56.0 * kEps) * kEps;
inline constexpr double kInsphereBound = (16.0 + 224.0 * kEps) * kEps;
/// Below this the rounding of subnormal products is no longer relative: leave it to the exact
/// stage.
inline constexpr double kMinPermanent = 0x1p-900;

/// Filtered sign of orient3d(a, b, c, p) in delmesh's convention (det[b-a; c-a; p-a]) from the
/// differences a-p, b-p, c-p. Returns +1 / -1 when certain, 0 when the exact stage must decide.
inline int orient3d_filter(const double* ad, const double* bd, const double* cd) {
  const double bc = bd[1] * cd[2] - bd[2] * cd[1];
  const double ca = cd[1] * ad[2] - cd[2] * ad[1];
  const double ab = ad[1] * bd[2] - ad[2] * bd[1];
  // det[a-p; b-p; c-p] = -orient3d(a,b,c,p).
  const double det = ad[0] * bc + bd[0] * ca + cd[0] * ab;
  const double perm = (std::fabs(bd[1] * cd[2]) + std::fabs(bd[2] * cd[1])) * std::fabs(ad[0]) +
                      (std::fabs(cd[1] * ad[2]) + std::fabs(cd[2] * ad[1])) * std::fabs(bd[0]) +
                      (std::fabs(ad[1] * bd[2]) + std::fabs(ad[2] * bd[1])) * std::fabs(cd[0]);
  const double bound = kOrient3dBound * perm;
  if (!(perm >= kMinPermanent)) return 0;
  if (det > bound) return -1;
  if (-det > bound) return 1;
  return 0;
}

/// Filtered sign of insphere(a, b, c, d, p) in delmesh's convention (> 0 iff p is inside the
/// sphere of the positively oriented tet abcd) from the differences a-p ... d-p.
/// Returns +1 / -1 when certain, 0 when the exact stage must decide.
inline int insphere_filter(const double* ae, const double* be, const double* ce,
                           const double* de) {
  const double aexbey = ae[0] * be[1], bexaey = be[0] * ae[1];
  const double bexcey = be[0] * ce[1], cexbey = ce[0] * be[1];
  const double cexdey = ce[0] * de[1], dexcey = de[0] * ce[1];
  const double dexaey = de[0] * ae[1], aexdey = ae[0] * de[1];
  const double aexcey = ae[0] * ce[1], cexaey = ce[0] * ae[1];
  const double bexdey = be[0] * de[1], dexbey = de[0] * be[1];
  const double ab = aexbey - bexaey, bc = bexcey - cexbey, cd = cexdey - dexcey;
  const double da = dexaey - aexdey, ac = aexcey - cexaey, bd = bexdey - dexbey;
  const double abc = ae[2] * bc - be[2] * ac + ce[2] * ab;
  const double bcd = be[2] * cd - ce[2] * bd + de[2] * bc;
  const double cda = ce[2] * da + de[2] * ac + ae[2] * cd;
  const double dab = de[2] * ab + ae[2] * bd + be[2] * da;
  const double alift = ae[0] * ae[0] + ae[1] * ae[1] + ae[2] * ae[2];
  const double blift = be[0] * be[0] + be[1] * be[1] + be[2] * be[2];
  const double clift = ce[0] * ce[0] + ce[1] * ce[1] + ce[2] * ce[2];
  const double dlift = de[0] * de[0] + de[1] * de[1] + de[2] * de[2];
  // The 4x4 determinant of rows (x, y, z, x²+y²+z²) of a-p ... d-p, expanded along the lift
  // column. It is negative when p is inside the sphere of a positively oriented abcd.
  const double det = (dlift * abc - clift * dab) + (blift * cda - alift * bcd);

  const double aez = std::fabs(ae[2]), bez = std::fabs(be[2]);
  const double cez = std::fabs(ce[2]), dez = std::fabs(de[2]);
  const double abp = std::fabs(aexbey) + std::fabs(bexaey);
  const double bcp = std::fabs(bexcey) + std::fabs(cexbey);
  const double cdp = std::fabs(cexdey) + std::fabs(dexcey);
  const double dap = std::fabs(dexaey) + std::fabs(aexdey);
  const double acp = std::fabs(aexcey) + std::fabs(cexaey);
  const double bdp = std::fabs(bexdey) + std::fabs(dexbey);
  const double perm = (cdp * bez + bdp * cez + bcp * dez) * alift +
                      (dap * cez + acp * dez + cdp * aez) * blift +
                      (abp * dez + bdp * aez + dap * bez) * clift +
                      (bcp * aez + acp * bez + abp * cez) * dlift;
  const double bound = kInsphereBound * perm;
  if (!(perm >= kMinPermanent)) return 0;
  if (det > bound) return -1;
  if (-det > bound) return 1;
  return 0;
}

}  // namespace delmesh::detail
