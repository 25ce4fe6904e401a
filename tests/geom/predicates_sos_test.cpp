/// \file
/// Simulation of Simplicity: the `_sos` predicates against a brute-force expansion of the
/// perturbed determinant in integers, never Zero where promised, antisymmetric under odd
/// permutations of (point, index) pairs (all 6/24/120 permutations), and equal to the exact sign
/// whenever that is non-zero.

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "geom/predicates_reference.hpp"

namespace delmesh::geom {
namespace {

using testing::Case;
using testing::Generator;
using testing::IntegerPoints;
using testing::Kind;

/// Which predicate a brute-force expansion is for.
enum class Pred { Orient2d, Orient3d, Incircle, Insphere };

int npoints(Pred p) {
  return p == Pred::Orient2d ? 3 : (p == Pred::Insphere ? 5 : 4);
}
int dimension(Pred p) {
  return (p == Pred::Orient2d || p == Pred::Incircle) ? 2 : 3;
}
bool lifted(Pred p) {
  return p == Pred::Incircle || p == Pred::Insphere;
}
/// The predicate is +det or -det of its matrix [[p, (|p|^2), 1]] (predicates.hpp conventions).
int outer_sign(Pred p) {
  return (p == Pred::Orient3d || p == Pred::Insphere) ? -1 : 1;
}

/// Determinant of a small integer matrix by Laplace expansion along the first row.
mpz_class determinant(const std::vector<std::vector<mpz_class>>& m) {
  const std::size_t n = m.size();
  if (n == 1) return m[0][0];
  mpz_class sum = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (m[0][j] == 0) continue;
    std::vector<std::vector<mpz_class>> sub(n - 1);
    for (std::size_t i = 1; i < n; ++i)
      for (std::size_t k = 0; k < n; ++k)
        if (k != j) sub[i - 1].push_back(m[i][k]);
    const mpz_class t = m[0][j] * determinant(sub);
    if (j % 2 == 0)
      sum += t;
    else
      sum -= t;
  }
  return sum;
}

/// A perturbable entry: (rank of the point, column) and the exponent bit of its epsilon power.
struct Entry {
  int rank, col, bit;
};

/// All sets of perturbable entries with distinct ranks and columns (the monomials of the perturbed
/// determinant that can have a non-zero coefficient), sorted by increasing epsilon exponent.
/// Coordinates: entry (rank r, column j) has exponent 2^(d r + j) (Edelsbrunner-Mücke); lifts:
/// entry (rank r, lift column) has exponent r + 1, which orders single entries the same way as
/// the bit 2^r, and two lift entries never share a monomial (same column).
std::vector<std::vector<Entry>> monomials(Pred p) {
  const int n = npoints(p), d = dimension(p);
  std::vector<Entry> entries;
  if (lifted(p)) {
    for (int r = 0; r < n; ++r) entries.push_back({r, d, r});
  } else {
    for (int r = 0; r < n; ++r)
      for (int j = 0; j < d; ++j) entries.push_back({r, j, d * r + j});
  }
  std::vector<std::pair<std::uint64_t, std::vector<Entry>>> sets;
  const int ne = static_cast<int>(entries.size());
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << ne); ++mask) {
    std::vector<Entry> s;
    std::uint64_t key = 0, rows = 0, cols = 0;
    bool ok = true;
    for (int e = 0; e < ne && ok; ++e) {
      if (!((mask >> e) & 1)) continue;
      const Entry& en = entries[static_cast<std::size_t>(e)];
      if (((rows >> en.rank) & 1) || ((cols >> en.col) & 1)) ok = false;
      rows |= std::uint64_t{1} << en.rank;
      cols |= std::uint64_t{1} << en.col;
      key |= std::uint64_t{1} << en.bit;
      s.push_back(en);
    }
    if (ok) sets.emplace_back(key, s);
  }
  std::sort(sets.begin(), sets.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::vector<Entry>> out;
  for (auto& s : sets) out.push_back(s.second);
  return out;
}

/// The sign of the perturbed predicate by brute force: for each monomial in order, the
/// coefficient is the determinant with the rows of its entries replaced by unit vectors.
/// `*depth` receives the position of the deciding monomial (0: the unperturbed determinant).
int sos_brute_force(Pred p, const double* const* pts, const std::uint64_t* ids, int* depth) {
  static const std::vector<std::vector<Entry>> mono[4] = {
      monomials(Pred::Orient2d), monomials(Pred::Orient3d), monomials(Pred::Incircle),
      monomials(Pred::Insphere)};
  const int n = npoints(p), d = dimension(p);
  IntegerPoints ip;
  ip.set(n, d, pts);
  // rank[i] = rank of ids[i]; row_of_rank[r] = i.
  std::vector<int> row_of_rank(static_cast<std::size_t>(n));
  std::iota(row_of_rank.begin(), row_of_rank.end(), 0);
  std::sort(row_of_rank.begin(), row_of_rank.end(), [&](int x, int y) { return ids[x] < ids[y]; });
  const int cols = lifted(p) ? d + 2 : d + 1;
  std::vector<std::vector<mpz_class>> m(static_cast<std::size_t>(n),
                                        std::vector<mpz_class>(static_cast<std::size_t>(cols)));
  for (int i = 0; i < n; ++i) {
    auto& row = m[static_cast<std::size_t>(i)];
    mpz_class lift = 0;
    for (int k = 0; k < d; ++k) {
      row[static_cast<std::size_t>(k)] = ip(i, k);
      lift += ip(i, k) * ip(i, k);
    }
    if (lifted(p)) row[static_cast<std::size_t>(d)] = lift;
    row[static_cast<std::size_t>(cols - 1)] = 1;
  }
  *depth = 0;
  for (const auto& s : mono[static_cast<int>(p)]) {
    auto mm = m;
    for (const Entry& e : s) {
      auto& row = mm[static_cast<std::size_t>(row_of_rank[static_cast<std::size_t>(e.rank)])];
      for (auto& x : row) x = 0;
      row[static_cast<std::size_t>(e.col)] = 1;
    }
    const int sg = sgn(determinant(mm));
    if (sg != 0) return outer_sign(p) * sg;
    ++*depth;
  }
  return 0;
}

Sign call_sos(Pred p, const double* const* q, const std::uint64_t* id) {
  switch (p) {
    case Pred::Orient2d:
      return orient2d_sos(q[0], q[1], q[2], id[0], id[1], id[2]);
    case Pred::Orient3d:
      return orient3d_sos(q[0], q[1], q[2], q[3], id[0], id[1], id[2], id[3]);
    case Pred::Incircle:
      return incircle_sos(q[0], q[1], q[2], q[3], id[0], id[1], id[2], id[3]);
    case Pred::Insphere:
      return insphere_sos(q[0], q[1], q[2], q[3], q[4], id[0], id[1], id[2], id[3], id[4]);
  }
  return Sign::Zero;
}

Sign call_exact(Pred p, const double* const* q) {
  switch (p) {
    case Pred::Orient2d:
      return orient2d(q[0], q[1], q[2]);
    case Pred::Orient3d:
      return orient3d(q[0], q[1], q[2], q[3]);
    case Pred::Incircle:
      return incircle(q[0], q[1], q[2], q[3]);
    case Pred::Insphere:
      return insphere(q[0], q[1], q[2], q[3], q[4]);
  }
  return Sign::Zero;
}

/// Random distinct indices: small, large, and near 2^64.
void random_indices(std::mt19937_64& rng, int n, std::uint64_t* id) {
  const int style = static_cast<int>(rng() % 3);
  for (int i = 0; i < n; ++i) {
    for (;;) {
      std::uint64_t v = rng();
      if (style == 0) v %= 16;
      if (style == 2) v = ~std::uint64_t{0} - (v % 64);
      bool fresh = true;
      for (int j = 0; j < i; ++j) fresh = fresh && id[j] != v;
      if (fresh) {
        id[i] = v;
        break;
      }
    }
  }
}

/// Degenerate-rich inputs for SoS: tiny grids (ties in every coordinate, coincident points),
/// exactly degenerate lattice sets, and the generator's other kinds.
Case sos_case(Generator& g, Pred p, int variant) {
  const int n = npoints(p), d = dimension(p);
  Case c;
  switch (variant % 4) {
    case 0:  // coordinates in {0, 1}
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < d; ++k) c.p[i][k] = g.int_in(0, 1);
      return c;
    case 1:  // coordinates in {-1, 0, 1, 2}, a shared value per axis more often than not
      for (int k = 0; k < d; ++k) {
        const int shared = g.int_in(-1, 2);
        for (int i = 0; i < n; ++i) c.p[i][k] = g.int_in(0, 2) ? shared : g.int_in(-1, 2);
      }
      return c;
    case 2:
      return g.next(Kind::Degenerate);
    default:
      return g.next(Kind::SmallGrid);
  }
}

void check_against_brute_force(Pred p, long count, std::uint64_t seed) {
  const int n = npoints(p), d = dimension(p);
  Generator g(n, d, seed);
  long bad = 0, zero_exact = 0, checked = 0;
  std::vector<long> depths(20, 0);
  for (long it = 0; it < count; ++it) {
    const Case c = sos_case(g, p, static_cast<int>(it));
    const double* q[5] = {c.p[0], c.p[1], c.p[2], c.p[3], c.p[4]};
    std::uint64_t id[5];
    random_indices(g.rng(), n, id);
    const int got = to_int(call_sos(p, q, id));
    int depth = 0;
    const int want = sos_brute_force(p, q, id, &depth);
    ++depths[static_cast<std::size_t>(std::min(depth, 19))];
    zero_exact += call_exact(p, q) == Sign::Zero;
    ++checked;
    if (got != want && bad++ < 5)
      ADD_FAILURE() << "got " << got << " want " << want << " for\n" << c.str(n, d);
  }
  EXPECT_EQ(bad, 0);
  std::printf("%ld cases, %ld with an exactly zero unperturbed sign; decided by monomial #:",
              checked, zero_exact);
  for (std::size_t k = 0; k < depths.size(); ++k)
    if (depths[k]) std::printf(" %zu:%ld", k, depths[k]);
  std::printf("\n");
}

TEST(SosBruteForce, Orient2d) {
  check_against_brute_force(Pred::Orient2d, 100000, 1);
}
TEST(SosBruteForce, Orient3d) {
  check_against_brute_force(Pred::Orient3d, 100000, 2);
}
TEST(SosBruteForce, Incircle) {
  check_against_brute_force(Pred::Incircle, 100000, 3);
}
TEST(SosBruteForce, Insphere) {
  check_against_brute_force(Pred::Insphere, 50000, 4);
}

/// Never Zero: orient*_sos on any input (even coincident points); incircle/insphere_sos whenever
/// the first three/four points are not collinear/coplanar, and Zero exactly when all points are.
/// Equal to the exact sign when that is non-zero.
void check_never_zero_and_exact(Pred p, long count, std::uint64_t seed) {
  const int n = npoints(p), d = dimension(p);
  Generator g(n, d, seed);
  long bad_zero = 0, bad_exact = 0, zero_cases = 0;
  for (long it = 0; it < count; ++it) {
    const Case c = it % 2 ? sos_case(g, p, static_cast<int>(it / 2))
                          : g.next(static_cast<Kind>((it / 2) % static_cast<int>(Kind::kCount)));
    const double* q[5] = {c.p[0], c.p[1], c.p[2], c.p[3], c.p[4]};
    std::uint64_t id[5];
    random_indices(g.rng(), n, id);
    const Sign s = call_sos(p, q, id);
    const Sign e = call_exact(p, q);
    if (e != Sign::Zero && s != e) ++bad_exact;
    if (e == Sign::Zero) ++zero_cases;
    bool may_be_zero = false;
    if (p == Pred::Incircle) {
      may_be_zero =
          orient2d(q[0], q[1], q[2]) == Sign::Zero && orient2d(q[0], q[1], q[3]) == Sign::Zero &&
          orient2d(q[0], q[2], q[3]) == Sign::Zero && orient2d(q[1], q[2], q[3]) == Sign::Zero;
    } else if (p == Pred::Insphere) {
      may_be_zero = orient3d(q[0], q[1], q[2], q[3]) == Sign::Zero &&
                    orient3d(q[0], q[1], q[2], q[4]) == Sign::Zero &&
                    orient3d(q[0], q[1], q[3], q[4]) == Sign::Zero &&
                    orient3d(q[0], q[2], q[3], q[4]) == Sign::Zero &&
                    orient3d(q[1], q[2], q[3], q[4]) == Sign::Zero;
    }
    if ((s == Sign::Zero) != may_be_zero) ++bad_zero;
  }
  EXPECT_EQ(bad_zero, 0);
  EXPECT_EQ(bad_exact, 0);
  EXPECT_GT(zero_cases, count / 4) << "the inputs should be mostly degenerate";
}

TEST(SosNeverZero, Orient2d) {
  check_never_zero_and_exact(Pred::Orient2d, 200000, 11);
}
TEST(SosNeverZero, Orient3d) {
  check_never_zero_and_exact(Pred::Orient3d, 200000, 12);
}
TEST(SosNeverZero, Incircle) {
  check_never_zero_and_exact(Pred::Incircle, 200000, 13);
}
TEST(SosNeverZero, Insphere) {
  check_never_zero_and_exact(Pred::Insphere, 200000, 14);
}

/// All permutations of the (point, index) pairs: the sign times the permutation's parity is
/// constant.
void check_permutations(Pred p, long count, std::uint64_t seed) {
  const int n = npoints(p), d = dimension(p);
  Generator g(n, d, seed);
  long bad = 0, perms = 0;
  for (long it = 0; it < count; ++it) {
    const Case c = sos_case(g, p, static_cast<int>(it));
    std::uint64_t id[5];
    random_indices(g.rng(), n, id);
    std::array<int, 5> perm = {0, 1, 2, 3, 4};
    int expected = 0;
    bool first = true;
    do {
      int inversions = 0;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
          inversions += perm[static_cast<std::size_t>(i)] > perm[static_cast<std::size_t>(j)];
      const double* q[5];
      std::uint64_t pid[5];
      for (int i = 0; i < n; ++i) {
        q[i] = c.p[perm[static_cast<std::size_t>(i)]];
        pid[i] = id[perm[static_cast<std::size_t>(i)]];
      }
      const int v = to_int(call_sos(p, q, pid)) * (inversions % 2 ? -1 : 1);
      ++perms;
      if (first) expected = v;
      first = false;
      if (v != expected) ++bad;
    } while (std::next_permutation(perm.begin(), perm.begin() + n));
  }
  EXPECT_EQ(bad, 0) << "over " << perms << " permutations";
}

TEST(SosPermutation, Orient2d) {
  check_permutations(Pred::Orient2d, 20000, 21);
}
TEST(SosPermutation, Orient3d) {
  check_permutations(Pred::Orient3d, 8000, 22);
}
TEST(SosPermutation, Incircle) {
  check_permutations(Pred::Incircle, 8000, 23);
}
TEST(SosPermutation, Insphere) {
  check_permutations(Pred::Insphere, 2000, 24);
}

/// Two tetrahedra abcd and bace (both positively oriented) share the face abc; the local Delaunay
/// test must give the same answer from both sides: e in sphere(abcd) iff d in sphere(bace).
TEST(SosPermutation, InsphereFaceSymmetry) {
  Generator g(5, 3, 31);
  long bad = 0, tested = 0;
  for (int it = 0; it < 50000; ++it) {
    const Case c = sos_case(g, Pred::Insphere, it);
    const double *a = c.p[0], *b = c.p[1], *cc = c.p[2], *d = c.p[3], *e = c.p[4];
    if (orient3d(a, b, cc, d) != Sign::Positive || orient3d(b, a, cc, e) != Sign::Positive)
      continue;
    std::uint64_t id[5];
    random_indices(g.rng(), 5, id);
    ++tested;
    bad += insphere_sos(a, b, cc, d, e, id[0], id[1], id[2], id[3], id[4]) !=
           insphere_sos(b, a, cc, e, d, id[1], id[0], id[2], id[4], id[3]);
  }
  EXPECT_GT(tested, 1000);
  EXPECT_EQ(bad, 0);
}

TEST(SosExamples, CosphericalCube) {
  // The eight corners of a cube are cospherical; SoS still decides every five of them whose
  // first four span a tetrahedron, never Zero.
  double v[8][3];
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) v[i][k] = (i >> k) & 1;
  int decided = 0;
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 8; ++b)
      for (int c = 0; c < 8; ++c)
        for (int d = 0; d < 8; ++d)
          for (int e = 0; e < 8; ++e) {
            if (orient3d(v[a], v[b], v[c], v[d]) == Sign::Zero) continue;
            if (e == a || e == b || e == c || e == d) continue;
            ASSERT_EQ(insphere(v[a], v[b], v[c], v[d], v[e]), Sign::Zero);
            ASSERT_NE(insphere_sos(v[a], v[b], v[c], v[d], v[e], a, b, c, d, e), Sign::Zero);
            ++decided;
          }
  EXPECT_GT(decided, 0);
}

}  // namespace
}  // namespace delmesh::geom
