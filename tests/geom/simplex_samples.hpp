#pragma once
/// \file
/// Random triangles and tetrahedra for the construction and measure tests, in families of
/// increasing difficulty (well-shaped, needles, caps, slivers, near-flat, far from the origin),
/// and exact rational helpers (GMP) to compute reference results from the double inputs.

#include <gmpxx.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace delmesh::test {

using P3 = std::array<double, 3>;
using Tet = std::array<P3, 4>;
using Tri = std::array<P3, 3>;

enum class Family { Uniform, FarFromOrigin, Needle, Cap, Sliver, NearFlat };

inline const char* family_name(Family f) {
  switch (f) {
    case Family::Uniform:
      return "uniform";
    case Family::FarFromOrigin:
      return "far-from-origin";
    case Family::Needle:
      return "needle";
    case Family::Cap:
      return "cap";
    case Family::Sliver:
      return "sliver";
    case Family::NearFlat:
      return "near-flat";
  }
  return "?";
}

inline constexpr std::array<Family, 6> kAllFamilies = {Family::Uniform, Family::FarFromOrigin,
                                                       Family::Needle,  Family::Cap,
                                                       Family::Sliver,  Family::NearFlat};

class SimplexSampler {
 public:
  explicit SimplexSampler(std::uint64_t seed) : rng_(seed) {}

  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  /// 10^x for x uniform in [lo, hi].
  double log_uniform(double lo, double hi) { return std::pow(10.0, uniform(lo, hi)); }
  P3 point(double r) { return {uniform(-r, r), uniform(-r, r), uniform(-r, r)}; }

  /// A random rotation applied to p, then a translation.
  P3 place(const P3& p, const std::array<std::array<double, 3>, 3>& rot, const P3& t) {
    P3 q;
    for (int i = 0; i < 3; ++i)
      q[i] = rot[i][0] * p[0] + rot[i][1] * p[1] + rot[i][2] * p[2] + t[i];
    return q;
  }

  std::array<std::array<double, 3>, 3> rotation() {
    // Quaternion from four normals, normalised.
    std::normal_distribution<double> g;
    double w = g(rng_), x = g(rng_), y = g(rng_), z = g(rng_);
    const double n = std::sqrt(w * w + x * x + y * y + z * z);
    w /= n, x /= n, y /= n, z /= n;
    return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
             {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
             {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
  }

  Tet tet(Family f) {
    const auto rot = rotation();
    const double s = log_uniform(-3, 3);  // overall scale
    P3 t = point(s);
    Tet r;
    switch (f) {
      case Family::Uniform:
        for (auto& p : r) p = point(s);
        return r;
      case Family::FarFromOrigin: {
        t = point(s * log_uniform(2, 6));
        for (auto& p : r) p = place(point(s), rot, t);
        return r;
      }
      case Family::Needle: {
        const double h = s * log_uniform(1, 6);
        r[0] = place({0, 0, h}, rot, t);
        for (int i = 1; i < 4; ++i) r[i] = place(point(s), rot, t);
        return r;
      }
      case Family::Cap: {
        // Three points on a circle, the fourth just above the triangle's interior.
        for (int i = 0; i < 3; ++i) {
          const double a = uniform(0, 6.283185307179586);
          r[i] = place({s * std::cos(a), s * std::sin(a), 0}, rot, t);
        }
        const double h = s * log_uniform(-10, -1);
        r[3] = place({uniform(-0.3, 0.3) * s, uniform(-0.3, 0.3) * s, h}, rot, t);
        return r;
      }
      case Family::Sliver: {
        // Four points near a circle, lifted alternately: tiny volume, good radius-edge ratio.
        const double h = s * log_uniform(-10, -1);
        double a = uniform(0, 1.5);
        for (int i = 0; i < 4; ++i) {
          a += uniform(0.8, 2.0);
          r[i] = place({s * std::cos(a), s * std::sin(a), (i % 2 ? h : -h)}, rot, t);
        }
        return r;
      }
      case Family::NearFlat: {
        // The fourth point is an affine combination of the others plus a tiny normal offset.
        for (int i = 0; i < 3; ++i) r[i] = place(point(s), rot, t);
        const double l0 = uniform(-1, 2), l1 = uniform(-1, 2);
        const double h = s * log_uniform(-12, -2);
        P3 q;
        for (int k = 0; k < 3; ++k)
          q[k] = r[0][k] + l0 * (r[1][k] - r[0][k]) + l1 * (r[2][k] - r[0][k]) + rot[k][2] * h;
        r[3] = q;
        return r;
      }
    }
    return r;
  }

  /// Triangles of the same families (Sliver: nearly collinear with a vertex off the end;
  /// Cap: nearly collinear with the middle vertex off the line; Needle: one far vertex).
  Tri tri(Family f) {
    const auto rot = rotation();
    const double s = log_uniform(-3, 3);
    P3 t = point(s);
    Tri r;
    switch (f) {
      case Family::Uniform:
        for (auto& p : r) p = point(s);
        return r;
      case Family::FarFromOrigin:
        t = point(s * log_uniform(2, 6));
        for (auto& p : r) p = place(point(s), rot, t);
        return r;
      case Family::Needle:
        r[0] = place({uniform(-s, s), uniform(-s, s), 0}, rot, t);
        r[1] = place({uniform(-s, s), uniform(-s, s), 0}, rot, t);
        r[2] = place({s * log_uniform(1, 6), uniform(-s, s), 0}, rot, t);
        return r;
      case Family::Cap:
      case Family::NearFlat: {
        r[0] = place({-s, 0, 0}, rot, t);
        r[1] = place({s, 0, 0}, rot, t);
        const double x = f == Family::Cap ? uniform(-0.9, 0.9) : uniform(1.1, 5.0);
        r[2] = place({s * x, s * log_uniform(-12, -2), 0}, rot, t);
        return r;
      }
      case Family::Sliver:
        for (int i = 0; i < 3; ++i) {
          const double a = uniform(0, 6.283185307179586);
          r[i] = place({s * std::cos(a), s * std::sin(a), 0}, rot, t);
        }
        return r;
    }
    return r;
  }

  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

// --- exact helpers -----------------------------------------------------------------------------

using Q3 = std::array<mpq_class, 3>;

inline Q3 q3(const P3& p) {
  return {mpq_class(p[0]), mpq_class(p[1]), mpq_class(p[2])};
}
inline Q3 qsub(const Q3& a, const Q3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline mpq_class qdot(const Q3& a, const Q3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline Q3 qcross(const Q3& a, const Q3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline mpq_class qdet(const Q3& a, const Q3& b, const Q3& c) {
  return qdot(a, qcross(b, c));
}

/// sqrt of a non-negative rational, to 200 bits, rounded to double.
inline double qsqrt(const mpq_class& q) {
  mpf_class f(q, 200);
  return mpf_class(sqrt(f), 200).get_d();
}

/// A rational as long double (about 64 significant bits): hi + lo split through mpf.
inline long double to_ld(const mpf_class& f) {
  const double hi = f.get_d();
  const mpf_class rest(f - hi, 200);
  return static_cast<long double>(hi) + static_cast<long double>(rest.get_d());
}
inline long double to_ld(const mpq_class& q) {
  return to_ld(mpf_class(q, 200));
}
inline long double sqrt_ld(const mpq_class& q) {
  mpf_class f(q, 200);
  return to_ld(mpf_class(sqrt(f), 200));
}

/// |x - exact| as a double, exactly formed then rounded.
inline double qdist(const std::array<double, 3>& x, const Q3& exact) {
  mpq_class s = 0;
  for (int k = 0; k < 3; ++k) {
    const mpq_class d = mpq_class(x[k]) - exact[k];
    s += d * d;
  }
  return qsqrt(s);
}

/// Exact circumcenter of a tet: solve 2 (p_i - p_0) · x = |p_i|^2 - |p_0|^2 (Cramer). Returns
/// false when the tet is flat.
inline bool exact_tet_circumcenter(const Tet& t, Q3& c) {
  const Q3 a = q3(t[0]);
  Q3 e[3];
  mpq_class r[3];
  for (int i = 0; i < 3; ++i) {
    e[i] = qsub(q3(t[i + 1]), a);
    r[i] = qdot(e[i], e[i]) / 2;  // relative to a: e_i · x = |e_i|^2 / 2
  }
  const mpq_class det = qdet(e[0], e[1], e[2]);
  if (det == 0) return false;
  // x = (r0 (e1 x e2) + r1 (e2 x e0) + r2 (e0 x e1)) / det
  const Q3 c12 = qcross(e[1], e[2]), c20 = qcross(e[2], e[0]), c01 = qcross(e[0], e[1]);
  for (int k = 0; k < 3; ++k) c[k] = a[k] + (r[0] * c12[k] + r[1] * c20[k] + r[2] * c01[k]) / det;
  return true;
}

/// Exact circumcenter of a triangle in 3D: a + s u + t v with the 2x2 Gram system.
inline bool exact_triangle_circumcenter(const Tri& t, Q3& c) {
  const Q3 a = q3(t[0]);
  const Q3 u = qsub(q3(t[1]), a), v = qsub(q3(t[2]), a);
  const mpq_class uu = qdot(u, u), uv = qdot(u, v), vv = qdot(v, v);
  const mpq_class det = uu * vv - uv * uv;
  if (det == 0) return false;
  // [uu uv; uv vv] [s; t] = [uu/2; vv/2]
  const mpq_class s = (uu * vv / 2 - uv * vv / 2) / det;
  const mpq_class tt = (uu * vv / 2 - uv * uu / 2) / det;
  for (int k = 0; k < 3; ++k) c[k] = a[k] + s * u[k] + tt * v[k];
  return true;
}

}  // namespace delmesh::test
