#include "delaunay/hilbert_sort.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "delaunay/huge_pages.hpp"
#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/geom/predicates.hpp"

namespace delmesh {

namespace {

/// Spread the low 21 bits of x so that bit j lands on bit 3j.
std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1fffffu;
  x = (x | x << 32) & 0x001f00000000ffffull;
  x = (x | x << 16) & 0x001f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

/// splitmix64 finaliser: a cheap, well-mixed 64-bit hash.
std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

std::uint64_t bits_of(double v) {
  v += 0.0;  // -0.0 and +0.0 are the same point
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// LSD radix sort of 64-bit words by their bits [lo, hi), 11-bit digits; stable, so words equal
/// on those bits keep their order. Digits on which all words agree are skipped. `tmp` is scratch
/// of the same size.
void radix_sort(std::vector<std::uint64_t>& a, std::vector<std::uint64_t>& tmp, int lo, int hi) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
  const int passes = (hi - lo + kDigitBits - 1) / kDigitBits;
  const std::size_t n = a.size();
  if (n < 2 || passes <= 0) return;
  std::vector<std::size_t> count(std::size_t(passes) * kBuckets, 0);
  for (const std::uint64_t w : a)
    for (int p = 0; p < passes; ++p)
      ++count[p * kBuckets + ((w >> (lo + p * kDigitBits)) & (kBuckets - 1))];
  for (int p = 0; p < passes; ++p) {
    std::size_t* c = &count[p * kBuckets];
    bool trivial = false;
    for (std::size_t d = 0; d < kBuckets; ++d) {
      if (c[d] == n) trivial = true;
      if (c[d] != 0) break;
    }
    if (trivial) continue;
    std::size_t sum = 0;
    for (std::size_t d = 0; d < kBuckets; ++d) {
      const std::size_t k = c[d];
      c[d] = sum;
      sum += k;
    }
    const int shift = lo + p * kDigitBits;
    std::uint64_t* out = tmp.data();
    for (const std::uint64_t w : a) out[c[(w >> shift) & (kBuckets - 1)]++] = w;
    a.swap(tmp);
  }
}

}  // namespace

std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits) {
  std::uint32_t X[3] = {x, y, z};
  // Undo the excess work of the Gray-code construction, from the top bit down (Skilling 2004).
  // Branch-free: whether a coordinate bit is set is a coin toss for the branch predictor. When
  // bit q of X[i] is set, the low bits of X[0] are inverted; else the low bits of X[0] and X[i]
  // are exchanged (a no-op for i = 0).
  for (int j = bits - 1; j > 0; --j) {
    const std::uint32_t low = (1u << j) - 1;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t set = 0u - ((X[i] >> j) & 1u);
      const std::uint32_t t = (X[0] ^ X[i]) & low & ~set;
      X[0] ^= t ^ (low & set);
      X[i] ^= t;
    }
  }
  // Gray encode.
  X[1] ^= X[0];
  X[2] ^= X[1];
  std::uint32_t t = 0;
  for (int j = bits - 1; j > 0; --j) t ^= ((1u << j) - 1) & (0u - ((X[2] >> j) & 1u));
  X[0] ^= t;
  X[1] ^= t;
  X[2] ^= t;
  // The transposed index: bit j of X[0], X[1], X[2] are index bits 3j+2, 3j+1, 3j.
  return spread3(X[0]) << 2 | spread3(X[1]) << 1 | spread3(X[2]);
}

SpatialOrder brio_hilbert_order(std::span<const double> xyz, std::uint64_t seed,
                                bool spatial_sort) {
  SpatialOrder out;
  const std::size_t n = xyz.size() / 3;
  detail::reserve_huge(out.duplicate_of, n);
  out.duplicate_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.duplicate_of[i] = static_cast<VertexId>(i);
  if (n == 0) return out;

  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = xyz[k];
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const double v = xyz[3 * i + k];
      if (!geom::coordinate_in_range(v)) {
        throw InvalidInputError(
            std::isfinite(v) ? "delaunay: coordinate outside the exact range of the predicates"
                             : "delaunay: non-finite coordinate");
      }
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  // One 64-bit word per point: the curve index above the input index, so that one radix sort
  // on the index bits orders by curve and, among equal cells, by input index. The grid is
  // coarsened if both would not fit (only beyond 2^22 points).
  const int index_bits = std::max(1, static_cast<int>(std::bit_width(n - 1)));
  const int bits =
      std::min(std::clamp((static_cast<int>(std::bit_width(n)) + 2) / 3 + 6, 10, kHilbertBits),
               (64 - index_bits) / 3);
  const std::uint32_t max_cell = (1u << bits) - 1;
  const double scale = extent > 0 ? max_cell / extent : 0.0;
  const std::uint64_t index_mask = (std::uint64_t{1} << index_bits) - 1;

  std::vector<std::uint64_t> keys, scratch;
  detail::reserve_huge(keys, n);
  detail::reserve_huge(scratch, n);
  keys.resize(n);
  scratch.resize(n);
  // The BRIO round of a point comes from a hash of its coordinates (see below), computed here
  // while the points are read in input order: later, in curve order, they would be read at
  // random.
  std::vector<std::uint8_t> trailing_zeros;
  if (spatial_sort) {
    detail::reserve_huge(trailing_zeros, n);
    trailing_zeros.resize(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = &xyz[3 * i];
    if (spatial_sort) {
      const std::uint64_t h =
          mix64(bits_of(p[0]) ^ mix64(bits_of(p[1]) ^ mix64(bits_of(p[2]) ^ mix64(seed))));
      trailing_zeros[i] = static_cast<std::uint8_t>(std::min(std::countr_zero(h), 63));
    }
    std::uint32_t q[3];
    for (int k = 0; k < 3; ++k) {
      const double c = std::floor((p[k] - lo[k]) * scale);
      q[k] = c <= 0 ? 0u : (c >= max_cell ? max_cell : static_cast<std::uint32_t>(c));
    }
    keys[i] = hilbert_index_3d(q[0], q[1], q[2], bits) << index_bits | i;
  }
  radix_sort(keys, scratch, index_bits, index_bits + 3 * bits);
  std::vector<std::uint64_t>().swap(scratch);

  // Copies share the cell; points in one cell sit next to each other. Sort each run of equal
  // cells by coordinates (then by index, so the first copy is the lowest index).
  detail::reserve_huge(out.order, n);
  const auto index_of = [&](std::uint64_t w) { return static_cast<VertexId>(w & index_mask); };
  const auto less_xyz = [&](std::uint64_t a, std::uint64_t b) {
    const double* pa = &xyz[3 * std::size_t(index_of(a))];
    const double* pb = &xyz[3 * std::size_t(index_of(b))];
    for (int k = 0; k < 3; ++k)
      if (pa[k] != pb[k]) return pa[k] < pb[k];
    return index_of(a) < index_of(b);
  };
  const auto same_xyz = [&](std::uint64_t a, std::uint64_t b) {
    const double* pa = &xyz[3 * std::size_t(index_of(a))];
    const double* pb = &xyz[3 * std::size_t(index_of(b))];
    return pa[0] == pb[0] && pa[1] == pb[1] && pa[2] == pb[2];
  };
  for (std::size_t i = 0; i < n;) {
    const std::uint64_t cell = keys[i] >> index_bits;
    std::size_t j = i + 1;
    while (j < n && (keys[j] >> index_bits) == cell) ++j;
    if (j - i > 1) {
      std::sort(keys.begin() + i, keys.begin() + j, less_xyz);
      std::size_t first = i;
      out.order.push_back(index_of(keys[i]));
      for (std::size_t k = i + 1; k < j; ++k) {
        if (same_xyz(keys[k], keys[first])) {
          out.duplicate_of[index_of(keys[k])] = index_of(keys[first]);
          ++out.num_duplicates;
        } else {
          first = k;
          out.order.push_back(index_of(keys[k]));
        }
      }
    } else {
      out.order.push_back(index_of(keys[i]));
    }
    i = j;
  }
  std::vector<std::uint64_t>().swap(keys);
  const std::size_t m = out.order.size();
  if (!spatial_sort) {
    out.order.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (out.duplicate_of[i] == i) out.order.push_back(static_cast<VertexId>(i));
    out.insertion.resize(m);
    for (std::size_t i = 0; i < m; ++i) out.insertion[i] = static_cast<std::uint32_t>(i);
    return out;
  }

  // BRIO rounds: the first holds about 64 points, every next one doubles. Round r counted from
  // the last (r = 0 holds half the points) is the number of trailing zero bits of a hash of the
  // coordinates, capped. A stable counting sort by round keeps the curve order inside rounds.
  int rounds = 1;
  while (rounds < 40 && (m >> rounds) >= 64) ++rounds;
  std::vector<std::uint8_t> round;
  detail::reserve_huge(round, m);
  round.resize(m);
  std::vector<std::size_t> start(rounds + 1, 0);
  for (std::size_t i = 0; i < m; ++i) {
    const int tz = std::min(int{trailing_zeros[out.order[i]]}, rounds - 1);
    round[i] = static_cast<std::uint8_t>(rounds - 1 - tz);
    ++start[round[i] + 1];
  }
  for (int r = 0; r < rounds; ++r) start[r + 1] += start[r];
  detail::reserve_huge(out.insertion, m);
  out.insertion.resize(m);
  for (std::size_t i = 0; i < m; ++i)
    out.insertion[start[round[i]]++] = static_cast<std::uint32_t>(i);
  return out;
}

}  // namespace delmesh
