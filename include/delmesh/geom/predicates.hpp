#pragma once
/// \file
/// Exact geometric predicates on double coordinates.
///
/// Every predicate evaluates the sign of a polynomial in the input coordinates exactly:
/// a semi-static floating-point filter with a proven error bound decides almost all calls; the
/// rest go to an exact stage built on floating-point expansions (two-sum, two-product via FMA;
/// Shewchuk 1997, "Adaptive precision floating-point arithmetic and fast robust geometric
/// predicates"). The `_sos` variants add Simulation of Simplicity (Edelsbrunner & Mücke 1990):
/// ties are broken by a symbolic perturbation ordered by the caller's point indices, so every
/// algorithm in the project makes the same decision on the same points.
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
/// Input range: see docs/predicates.md and `kMaxCoordinate`/`kMinNonzeroCoordinate` below.

#include <cstdint>

#include "delmesh/geom/sign.hpp"

namespace delmesh::geom {

Sign orient2d(const double* a, const double* b, const double* c);
Sign incircle(const double* a, const double* b, const double* c, const double* d);
Sign orient3d(const double* a, const double* b, const double* c, const double* d);
Sign insphere(const double* a, const double* b, const double* c, const double* d,
              const double* e);

/// Symbolically perturbed variants. Indices must be pairwise distinct; they order the
/// perturbation. The result equals the exact sign whenever that is non-zero, never is Zero for
/// points with distinct coordinates (insphere_sos/incircle_sos: for a non-degenerate
/// tetrahedron/triangle abcd/abc), and changes sign under odd permutations of (point, index) pairs.
Sign orient2d_sos(const double* a, const double* b, const double* c, std::uint64_t ia,
                  std::uint64_t ib, std::uint64_t ic);
Sign incircle_sos(const double* a, const double* b, const double* c, const double* d,
                  std::uint64_t ia, std::uint64_t ib, std::uint64_t ic, std::uint64_t id);
Sign orient3d_sos(const double* a, const double* b, const double* c, const double* d,
                  std::uint64_t ia, std::uint64_t ib, std::uint64_t ic, std::uint64_t id);
Sign insphere_sos(const double* a, const double* b, const double* c, const double* d,
                  const double* e, std::uint64_t ia, std::uint64_t ib, std::uint64_t ic,
                  std::uint64_t id, std::uint64_t ie);

}  // namespace delmesh::geom
