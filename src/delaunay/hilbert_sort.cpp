#include "delmesh/delaunay/hilbert_sort.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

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

struct KeyIndex {
  std::uint64_t key;
  std::uint32_t index;
};

/// LSD radix sort by `key`, 11-bit digits; stable, so equal keys keep input order. Digits on
/// which all keys agree are skipped.
void radix_sort(std::vector<KeyIndex>& a) {
  constexpr int kDigitBits = 11;
  constexpr std::size_t kBuckets = std::size_t{1} << kDigitBits;
  constexpr int kPasses = (64 + kDigitBits - 1) / kDigitBits;
  const std::size_t n = a.size();
  if (n < 2) return;
  std::vector<std::size_t> count(kPasses * kBuckets, 0);
  for (const KeyIndex& e : a)
    for (int p = 0; p < kPasses; ++p) ++count[p * kBuckets + ((e.key >> (p * kDigitBits)) & (kBuckets - 1))];
  std::vector<KeyIndex> b(n);
  for (int p = 0; p < kPasses; ++p) {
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
    for (const KeyIndex& e : a) b[c[(e.key >> (p * kDigitBits)) & (kBuckets - 1)]++] = e;
    a.swap(b);
  }
}

}  // namespace

std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits) {
  std::uint32_t X[3] = {x, y, z};
  const std::uint32_t top = 1u << (bits - 1);
  // Undo the excess work of the Gray-code construction, from the top bit down (Skilling 2004).
  for (std::uint32_t q = top; q > 1; q >>= 1) {
    const std::uint32_t low = q - 1;
    for (int i = 0; i < 3; ++i) {
      if (X[i] & q) {
        X[0] ^= low;
      } else {
        const std::uint32_t t = (X[0] ^ X[i]) & low;
        X[0] ^= t;
        X[i] ^= t;
      }
    }
  }
  // Gray encode.
  X[1] ^= X[0];
  X[2] ^= X[1];
  std::uint32_t t = 0;
  for (std::uint32_t q = top; q > 1; q >>= 1)
    if (X[2] & q) t ^= q - 1;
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
  out.duplicate_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.duplicate_of[i] = static_cast<VertexId>(i);
  if (n == 0) return out;

  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = xyz[k];
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const double v = xyz[3 * i + k];
      if (!geom::coordinate_in_range(v)) {
        throw InvalidInputError(std::isfinite(v)
                                    ? "delaunay: coordinate outside the exact range of the predicates"
                                    : "delaunay: non-finite coordinate");
      }
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const int bits = std::clamp((static_cast<int>(std::bit_width(n)) + 2) / 3 + 6, 10, kHilbertBits);
  const std::uint32_t max_cell = (1u << bits) - 1;
  const double scale = extent > 0 ? max_cell / extent : 0.0;

  std::vector<KeyIndex> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = &xyz[3 * i];
    std::uint32_t q[3];
    for (int k = 0; k < 3; ++k) {
      const double c = std::floor((p[k] - lo[k]) * scale);
      q[k] = c <= 0 ? 0u : (c >= max_cell ? max_cell : static_cast<std::uint32_t>(c));
    }
    keys[i] = {hilbert_index_3d(q[0], q[1], q[2], bits), static_cast<std::uint32_t>(i)};
  }
  radix_sort(keys);

  // Copies share the key; points with equal keys sit next to each other. Sort each run of equal
  // keys by coordinates (then by index, so the first copy is the lowest index).
  out.order.reserve(n);
  const auto less_xyz = [&](const KeyIndex& a, const KeyIndex& b) {
    const double* pa = &xyz[3 * std::size_t(a.index)];
    const double* pb = &xyz[3 * std::size_t(b.index)];
    for (int k = 0; k < 3; ++k)
      if (pa[k] != pb[k]) return pa[k] < pb[k];
    return a.index < b.index;
  };
  const auto same_xyz = [&](const KeyIndex& a, const KeyIndex& b) {
    const double* pa = &xyz[3 * std::size_t(a.index)];
    const double* pb = &xyz[3 * std::size_t(b.index)];
    return pa[0] == pb[0] && pa[1] == pb[1] && pa[2] == pb[2];
  };
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && keys[j].key == keys[i].key) ++j;
    if (j - i > 1) {
      std::sort(keys.begin() + i, keys.begin() + j, less_xyz);
      std::size_t first = i;
      out.order.push_back(keys[i].index);
      for (std::size_t k = i + 1; k < j; ++k) {
        if (same_xyz(keys[k], keys[first])) {
          out.duplicate_of[keys[k].index] = keys[first].index;
          ++out.num_duplicates;
        } else {
          first = k;
          out.order.push_back(keys[k].index);
        }
      }
    } else {
      out.order.push_back(keys[i].index);
    }
    i = j;
  }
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
  std::vector<std::uint8_t> round(m);
  std::vector<std::size_t> start(rounds + 1, 0);
  for (std::size_t i = 0; i < m; ++i) {
    const double* p = &xyz[3 * std::size_t(out.order[i])];
    const std::uint64_t h =
        mix64(bits_of(p[0]) ^ mix64(bits_of(p[1]) ^ mix64(bits_of(p[2]) ^ mix64(seed))));
    const int tz = std::min(std::countr_zero(h), rounds - 1);
    round[i] = static_cast<std::uint8_t>(rounds - 1 - tz);
    ++start[round[i] + 1];
  }
  for (int r = 0; r < rounds; ++r) start[r + 1] += start[r];
  out.insertion.resize(m);
  for (std::size_t i = 0; i < m; ++i) out.insertion[start[round[i]]++] = static_cast<std::uint32_t>(i);
  return out;
}

}  // namespace delmesh
