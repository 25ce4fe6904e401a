#pragma once
/// \file
/// Exact reference values of the predicates in GMP arithmetic, and generators of test inputs.
///
/// A double is m 2^e with an integer m; scaling every coordinate of a call by the same power of
/// two 2^-E (E the smallest exponent among them) makes them all integers without changing the
/// sign of any of the homogeneous determinants, so the reference evaluates them in mpz integers
/// (the same exact rational arithmetic as mpq, without the gcd normalisations that make mpq about
/// five times slower). `RationalReference` evaluates the plain formulas in mpq_class directly from
/// the doubles; the tests cross-check the two.

#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"

namespace delmesh::geom::testing {

inline int sign_int(const mpz_class& v) {
  return sgn(v);
}
inline int sign_int(const mpq_class& v) {
  return sgn(v);
}

/// Number of cases per predicate: DELMESH_PREDICATE_CASES overrides the default.
inline long case_count(long default_count) {
  if (const char* s = std::getenv("DELMESH_PREDICATE_CASES")) {
    const long n = std::strtol(s, nullptr, 10);
    if (n > 0) return n;
  }
  return default_count;
}

/// Integer images of up to 5 points of dimension 2 or 3 under a common power-of-two scaling.
class IntegerPoints {
 public:
  void set(int count, int dim, const double* const* pts) {
    n_ = count;
    dim_ = dim;
    int emin = 1 << 20;
    for (int i = 0; i < count; ++i)
      for (int k = 0; k < dim; ++k) {
        const double x = pts[i][k];
        if (x == 0) continue;
        int e;
        const double f = std::frexp(x, &e);  // x = f 2^e, 0.5 <= |f| < 1
        mant_[i][k] = static_cast<std::int64_t>(std::ldexp(f, 53));
        exp_[i][k] = e - 53;
        emin = std::min(emin, e - 53);
      }
    for (int i = 0; i < count; ++i)
      for (int k = 0; k < dim; ++k) {
        mpz_class& v = x_[i][k];
        if (pts[i][k] == 0) {
          v = 0;
          continue;
        }
        mpz_set_si(v.get_mpz_t(), static_cast<long>(mant_[i][k]));
        mpz_mul_2exp(v.get_mpz_t(), v.get_mpz_t(), static_cast<unsigned long>(exp_[i][k] - emin));
      }
  }
  const mpz_class& operator()(int i, int k) const { return x_[i][k]; }
  int size() const { return n_; }
  int dim() const { return dim_; }

 private:
  int n_ = 0, dim_ = 0;
  std::int64_t mant_[5][3] = {};
  int exp_[5][3] = {};
  mpz_class x_[5][3];
};

/// Exact signs with the conventions of predicates.hpp, evaluated in integers.
class Reference {
 public:
  int orient2d(const double* a, const double* b, const double* c) {
    const double* p[3] = {a, b, c};
    ip_.set(3, 2, p);
    for (int k = 0; k < 2; ++k) {
      d_[0][k] = ip_(1, k) - ip_(0, k);
      d_[1][k] = ip_(2, k) - ip_(0, k);
    }
    t0_ = d_[0][0] * d_[1][1];
    t1_ = d_[0][1] * d_[1][0];
    t0_ -= t1_;
    return sign_int(t0_);
  }

  int orient3d(const double* a, const double* b, const double* c, const double* d) {
    const double* p[4] = {a, b, c, d};
    ip_.set(4, 3, p);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) d_[i][k] = ip_(i + 1, k) - ip_(0, k);
    det3(d_[0], d_[1], d_[2], acc_);
    return sign_int(acc_);
  }

  int incircle(const double* a, const double* b, const double* c, const double* d) {
    const double* p[4] = {a, b, c, d};
    ip_.set(4, 2, p);
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 2; ++k) d_[i][k] = ip_(i, k) - ip_(3, k);
      lift_[i] = d_[i][0] * d_[i][0];
      t0_ = d_[i][1] * d_[i][1];
      lift_[i] += t0_;
    }
    // lp m(q,r) - lq m(p,r) + lr m(p,q)
    minor2(d_[1], d_[2], t0_);
    acc_ = lift_[0] * t0_;
    minor2(d_[0], d_[2], t0_);
    t1_ = lift_[1] * t0_;
    acc_ -= t1_;
    minor2(d_[0], d_[1], t0_);
    t1_ = lift_[2] * t0_;
    acc_ += t1_;
    return sign_int(acc_);
  }

  int insphere(const double* a, const double* b, const double* c, const double* d,
               const double* e) {
    const double* p[5] = {a, b, c, d, e};
    ip_.set(5, 3, p);
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 3; ++k) d_[i][k] = ip_(i, k) - ip_(4, k);
      lift_[i] = d_[i][0] * d_[i][0];
      t0_ = d_[i][1] * d_[i][1];
      lift_[i] += t0_;
      t0_ = d_[i][2] * d_[i][2];
      lift_[i] += t0_;
    }
    // lp det3(q,r,s) - lq det3(p,r,s) + lr det3(p,q,s) - ls det3(p,q,r)
    det3(d_[1], d_[2], d_[3], m_);
    acc_ = lift_[0] * m_;
    det3(d_[0], d_[2], d_[3], m_);
    t1_ = lift_[1] * m_;
    acc_ -= t1_;
    det3(d_[0], d_[1], d_[3], m_);
    t1_ = lift_[2] * m_;
    acc_ += t1_;
    det3(d_[0], d_[1], d_[2], m_);
    t1_ = lift_[3] * m_;
    acc_ -= t1_;
    return sign_int(acc_);
  }

  const IntegerPoints& points() const { return ip_; }

 private:
  void minor2(const mpz_class* u, const mpz_class* v, mpz_class& out) {
    out = u[0] * v[1];
    t2_ = u[1] * v[0];
    out -= t2_;
  }
  void det3(const mpz_class* u, const mpz_class* v, const mpz_class* w, mpz_class& out) {
    minor2(v, w, t3_);
    out = u[2] * t3_;
    minor2(u, w, t3_);
    t4_ = v[2] * t3_;
    out -= t4_;
    minor2(u, v, t3_);
    t4_ = w[2] * t3_;
    out += t4_;
  }

  IntegerPoints ip_;
  mpz_class d_[4][3], lift_[4], t0_, t1_, t2_, t3_, t4_, m_, acc_;
};

/// The same determinants in mpq_class straight from the doubles (mpq_class(double) is exact).
struct RationalReference {
  static int orient2d(const double* a, const double* b, const double* c) {
    const mpq_class px = mpq_class(b[0]) - a[0], py = mpq_class(b[1]) - a[1];
    const mpq_class qx = mpq_class(c[0]) - a[0], qy = mpq_class(c[1]) - a[1];
    return sign_int(mpq_class(px * qy - py * qx));
  }
  static mpq_class det3(const mpq_class* u, const mpq_class* v, const mpq_class* w) {
    const mpq_class m0 = v[1] * w[2] - v[2] * w[1];
    const mpq_class m1 = v[0] * w[2] - v[2] * w[0];
    const mpq_class m2 = v[0] * w[1] - v[1] * w[0];
    return mpq_class(u[0] * m0 - u[1] * m1 + u[2] * m2);
  }
  static int orient3d(const double* a, const double* b, const double* c, const double* d) {
    mpq_class p[3], q[3], r[3];
    for (int k = 0; k < 3; ++k) {
      p[k] = mpq_class(b[k]) - a[k];
      q[k] = mpq_class(c[k]) - a[k];
      r[k] = mpq_class(d[k]) - a[k];
    }
    return sign_int(det3(p, q, r));
  }
  static int incircle(const double* a, const double* b, const double* c, const double* d) {
    const double* pts[3] = {a, b, c};
    mpq_class m[3][3];
    for (int i = 0; i < 3; ++i) {
      m[i][0] = mpq_class(pts[i][0]) - d[0];
      m[i][1] = mpq_class(pts[i][1]) - d[1];
      m[i][2] = m[i][0] * m[i][0] + m[i][1] * m[i][1];
    }
    return sign_int(det3(m[0], m[1], m[2]));
  }
  static int insphere(const double* a, const double* b, const double* c, const double* d,
                      const double* e) {
    // insphere = -det[[p - e, |p - e|^2]] (4x4), expanded along the lift column.
    const double* pts[4] = {a, b, c, d};
    mpq_class m[4][3], l[4];
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 3; ++k) m[i][k] = mpq_class(pts[i][k]) - e[k];
      l[i] = m[i][0] * m[i][0] + m[i][1] * m[i][1] + m[i][2] * m[i][2];
    }
    const mpq_class det = -l[0] * det3(m[1], m[2], m[3]) + l[1] * det3(m[0], m[2], m[3]) -
                          l[2] * det3(m[0], m[1], m[3]) + l[3] * det3(m[0], m[1], m[2]);
    return -sign_int(det);
  }
};

/// Up to five points of dimension <= 3 (unused coordinates are 0).
struct Case {
  double p[5][3] = {};
  const double* a() const { return p[0]; }
  const double* b() const { return p[1]; }
  const double* c() const { return p[2]; }
  const double* d() const { return p[3]; }
  const double* e() const { return p[4]; }
  std::string str(int n, int dim) const {
    std::string s;
    char buf[64];
    for (int i = 0; i < n; ++i) {
      s += "  (";
      for (int k = 0; k < dim; ++k) {
        std::snprintf(buf, sizeof buf, "%s%a", k ? ", " : "", p[i][k]);
        s += buf;
      }
      s += ")\n";
    }
    return s;
  }
};

/// Lattice points on x^2 + y^2 (+ z^2) = R, for a few R with many representations.
inline const std::vector<std::vector<std::array<int, 3>>>& lattice_spheres(int dim) {
  static const auto make = [](int d) {
    std::vector<std::vector<std::array<int, 3>>> out;
    const std::vector<int> radii2 =
        d == 2 ? std::vector<int>{25, 65, 325, 1105, 5525, 27625, 71825}
               : std::vector<int>{9, 27, 50, 83, 101, 125, 169, 325, 1105, 2025};
    for (const int r2 : radii2) {
      std::vector<std::array<int, 3>> pts;
      const int r = static_cast<int>(std::sqrt(static_cast<double>(r2))) + 1;
      for (int x = -r; x <= r; ++x)
        for (int y = -r; y <= r; ++y)
          for (int z = (d == 3 ? -r : 0); z <= (d == 3 ? r : 0); ++z)
            if (x * x + y * y + z * z == r2) pts.push_back({x, y, z});
      out.push_back(std::move(pts));
    }
    return out;
  };
  static const auto two = make(2);
  static const auto three = make(3);
  return dim == 2 ? two : three;
}

/// Which kind of input a generator produces.
enum class Kind {
  Uniform,          ///< uniform in [-1,1]^d
  UniformScaled,    ///< uniform, the whole set scaled by 2^s across the documented range
  MixedMagnitudes,  ///< every coordinate with its own exponent across the documented range
  Degenerate,       ///< exactly collinear/coplanar/cocircular/cospherical lattice points,
                    ///< translated and scaled by powers of two (still exact)
  NearDegenerate,   ///< the same with 1..3 coordinates moved by 1..2 ulps
  NearlyOnSurface,  ///< random points on a line/plane/circle/sphere rounded to double
  SmallGrid,        ///< coordinates in {-2..2}: many exact ties and duplicates
  kCount
};

inline const char* kind_name(Kind k) {
  static const char* names[] = {"uniform",    "uniform-scaled",  "mixed-magnitudes",
                                "degenerate", "near-degenerate", "nearly-on-surface",
                                "small-grid"};
  return names[static_cast<int>(k)];
}

/// Keeps a coordinate inside the documented range (the generators only ever produce such).
inline double clamp_to_range(double x) {
  if (coordinate_in_range(x)) return x;
  if (std::isnan(x)) return 0;
  const double m = std::fabs(x);
  if (m < kMinNonzeroCoordinate) return 0;
  return std::copysign(kMaxCoordinate, x);
}

/// Random inputs for a predicate of `npts` points (3 orient2d, 4 incircle/orient3d, 5 insphere)
/// in dimension `dim`. For Degenerate/NearDegenerate/NearlyOnSurface, the degeneracy is the one
/// of that predicate (collinear for orient2d, coplanar for orient3d, cocircular for incircle,
/// cospherical for insphere).
class Generator {
 public:
  Generator(int npts, int dim, std::uint64_t seed) : npts_(npts), dim_(dim), rng_(seed) {}

  Case next(Kind kind) {
    Case c;
    switch (kind) {
      case Kind::Uniform:
        for_each_of(c, [&](double& x) { x = uniform(); });
        break;
      case Kind::UniformScaled: {
        const int s = int_in(-150, 190);
        for_each_of(c, [&](double& x) { x = std::ldexp(uniform(), s); });
        break;
      }
      case Kind::MixedMagnitudes:
        for_each_of(c, [&](double& x) {
          const int r = int_in(0, 9);
          if (r == 0) {
            x = 0;
          } else {
            x = std::ldexp(1.0 + uniform01(), int_in(-160, 199));
            if (r < 5) x = -x;
          }
        });
        break;
      case Kind::Degenerate:
        c = degenerate();
        break;
      case Kind::NearDegenerate: {
        c = degenerate();
        const int moves = int_in(1, 3);
        for (int m = 0; m < moves; ++m) {
          double& x = c.p[int_in(0, npts_ - 1)][int_in(0, dim_ - 1)];
          const int ulps = int_in(1, 2);
          const double dir = int_in(0, 1) ? HUGE_VAL : -HUGE_VAL;
          if (x == 0) {
            x = std::copysign(kMinNonzeroCoordinate, dir);
          } else {
            for (int u = 0; u < ulps; ++u) x = std::nextafter(x, dir);
          }
        }
        break;
      }
      case Kind::NearlyOnSurface:
        c = nearly_on_surface();
        break;
      case Kind::SmallGrid:
        for_each_of(c, [&](double& x) { x = int_in(-2, 2); });
        break;
      case Kind::kCount:
        break;
    }
    for (int i = 0; i < npts_; ++i)
      for (int k = 0; k < dim_; ++k) c.p[i][k] = clamp_to_range(c.p[i][k]);
    return c;
  }

  int int_in(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  double uniform() { return std::uniform_real_distribution<double>(-1.0, 1.0)(rng_); }
  double uniform01() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  std::mt19937_64& rng() { return rng_; }

 private:
  template <class F>
  void for_each_of(Case& c, F f) {
    for (int i = 0; i < npts_; ++i)
      for (int k = 0; k < dim_; ++k) f(c.p[i][k]);
  }

  /// Translation by integers up to 2^40 (lattice coordinates stay exact integers below 2^53),
  /// then scaling by 2^s, |s| <= 150, which keeps every coordinate exact and in range.
  void translate_and_scale(Case& c) {
    const int t = int_in(0, 40);
    double shift[3] = {0, 0, 0};
    for (int k = 0; k < dim_; ++k)
      shift[k] = std::round(std::ldexp(static_cast<double>(int_in(-(1 << 20), 1 << 20)), t - 20));
    const int s = int_in(-150, 150);
    for (int i = 0; i < npts_; ++i)
      for (int k = 0; k < dim_; ++k) c.p[i][k] = std::ldexp(c.p[i][k] + shift[k], s);
  }

  Case degenerate() {
    Case c;
    const int variant = int_in(0, 3);
    if (npts_ == 3 || (npts_ == 4 && dim_ == 3)) {
      // Collinear (orient2d) or coplanar (orient3d): o + s u + t v with integers.
      long o[3], u[3], v[3];
      const int big = variant == 0 ? 3 : (variant == 1 ? 100 : 10000);
      for (int k = 0; k < 3; ++k) {
        o[k] = int_in(-big, big);
        u[k] = int_in(-big, big);
        v[k] = dim_ == 2 ? 0 : int_in(-big, big);
      }
      for (int i = 0; i < npts_; ++i) {
        const long s = int_in(-big, big), t = int_in(-big, big);
        for (int k = 0; k < dim_; ++k) c.p[i][k] = static_cast<double>(o[k] + s * u[k] + t * v[k]);
      }
      if (variant == 3) {
        // A duplicate point or a repeated coordinate pattern.
        const int i = int_in(0, npts_ - 1), j = int_in(0, npts_ - 1);
        for (int k = 0; k < dim_; ++k) c.p[i][k] = c.p[j][k];
      }
    } else {
      // Cocircular (incircle) or cospherical (insphere) lattice points.
      const auto& spheres = lattice_spheres(dim_);
      const auto& pts =
          spheres[static_cast<std::size_t>(int_in(0, static_cast<int>(spheres.size()) - 1))];
      long center[3];
      for (int k = 0; k < 3; ++k) center[k] = int_in(-1000, 1000);
      for (int i = 0; i < npts_; ++i) {
        const auto& q = pts[static_cast<std::size_t>(int_in(0, static_cast<int>(pts.size()) - 1))];
        for (int k = 0; k < dim_; ++k) c.p[i][k] = static_cast<double>(center[k] + q[k]);
      }
      if (variant == 3) {
        // One point anywhere: only the others are cospherical (still often an exact zero when
        // it duplicates one of them).
        const int i = int_in(0, npts_ - 1), j = int_in(0, npts_ - 1);
        for (int k = 0; k < dim_; ++k) c.p[i][k] = c.p[j][k];
      }
    }
    translate_and_scale(c);
    return c;
  }

  Case nearly_on_surface() {
    Case c;
    const int s = int_in(-100, 100);
    if (npts_ == 3 || (npts_ == 4 && dim_ == 3)) {
      double o[3], u[3], v[3];
      for (int k = 0; k < 3; ++k) {
        o[k] = uniform();
        u[k] = uniform();
        v[k] = dim_ == 2 ? 0 : uniform();
      }
      for (int i = 0; i < npts_; ++i) {
        const double a = uniform(), b = uniform();
        for (int k = 0; k < dim_; ++k) c.p[i][k] = std::ldexp(o[k] + a * u[k] + b * v[k], s);
      }
    } else {
      double center[3];
      for (int k = 0; k < 3; ++k) center[k] = uniform();
      const double r = 0.1 + uniform01();
      for (int i = 0; i < npts_; ++i) {
        double dir[3] = {uniform(), uniform(), dim_ == 3 ? uniform() : 0.0};
        const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        for (int k = 0; k < dim_; ++k)
          c.p[i][k] = std::ldexp(center[k] + r * dir[k] / (n > 0 ? n : 1.0), s);
      }
    }
    return c;
  }

  int npts_, dim_;
  std::mt19937_64 rng_;
};

}  // namespace delmesh::geom::testing
