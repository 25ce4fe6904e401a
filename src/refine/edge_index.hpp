#pragma once
/// \file
/// Open-addressing maps for the refiner's lookups by vertex ids: subsegments by edge key
/// (EdgeIndex), surface triangles by their sorted vertex triple (TriangleIndex), and the two
/// triangles of a facet at an edge (EdgeFacetIndex), and tets by their sorted vertices (TetIndex).

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "mesh/keys.hpp"

namespace delmesh::refine_detail {

/// Map from Key to Value: open addressing with linear probing in one array (load at most 1/2)
/// and backward-shift deletion, so a lookup is one probe sequence in one cache line or two,
/// where a node-based map costs two dependent misses. `Traits` gives `empty()`, a key that is
/// never stored, `hash(k)`, a 64-bit mix of the key (its high bits pick the home slot), and
/// `equal(a, b)`.
template <class Key, class Value, class Traits>
class OpenIndex {
 public:
  /// The value of k, or nullptr. The pointer is valid until the next insertion or erase.
  const Value* find(const Key& k) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = home(k);; i = (i + 1) & mask_) {
      const Slot& sl = slots_[i];
      if (Traits::equal(sl.key, k)) return &sl.value;
      if (Traits::equal(sl.key, Traits::empty())) return nullptr;
    }
  }
  Value* find(const Key& k) {
    return const_cast<Value*>(static_cast<const OpenIndex*>(this)->find(k));
  }
  bool count(const Key& k) const { return find(k) != nullptr; }
  Value at(const Key& k) const {
    const Value* v = find(k);
    if (!v) throw std::out_of_range("OpenIndex::at: no such key");
    return *v;
  }
  /// Adds k with value v unless k is there already (which keeps its value, as
  /// std::unordered_map::try_emplace does). Returns the stored value and whether it is new.
  std::pair<Value*, bool> try_emplace(const Key& k, const Value& v) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t i = home(k);
    for (; !(Traits::equal(slots_[i].key, Traits::empty())); i = (i + 1) & mask_)
      if (Traits::equal(slots_[i].key, k)) return {&slots_[i].value, false};
    slots_[i].key = k;
    slots_[i].value = v;
    ++size_;
    return {&slots_[i].value, true};
  }
  void emplace(const Key& k, const Value& v) { try_emplace(k, v); }
  /// Removes k (nothing when absent).
  void erase(const Key& k) {
    if (slots_.empty()) return;
    std::size_t i = home(k);
    while (!(Traits::equal(slots_[i].key, k))) {
      if (Traits::equal(slots_[i].key, Traits::empty())) return;
      i = (i + 1) & mask_;
    }
    // Shift back the entries of the run after i whose home is not between i and them.
    for (std::size_t j = (i + 1) & mask_; !(Traits::equal(slots_[j].key, Traits::empty()));
         j = (j + 1) & mask_) {
      const std::size_t h = home(slots_[j].key);
      const bool stays = i <= j ? (i < h && h <= j) : (i < h || h <= j);
      if (!stays) {
        slots_[i] = slots_[j];
        i = j;
      }
    }
    slots_[i].key = Traits::empty();
    --size_;
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  void clear() {
    slots_.clear();
    size_ = 0;
    mask_ = 0;
    shift_ = 64;
  }
  /// Room for n keys without growing: one allocation and one rehash, whatever n is.
  void reserve(std::size_t n) {
    if (2 * n > slots_.size()) rehash(std::bit_ceil(std::max<std::size_t>(64, 2 * n)));
  }

 private:
  struct Slot {
    Key key = Traits::empty();
    Value value{};
  };
  std::size_t home(const Key& k) const {
    return shift_ >= 64 ? 0 : static_cast<std::size_t>(Traits::hash(k) >> shift_);
  }
  void grow() { rehash(slots_.empty() ? 64 : 2 * slots_.size()); }
  /// Moves every entry into a table of cap slots (a power of two).
  void rehash(std::size_t cap) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(cap, Slot{});
    mask_ = cap - 1;
    shift_ = 64 - std::countr_zero(cap);
    for (const Slot& sl : old)
      if (!(Traits::equal(sl.key, Traits::empty()))) {
        std::size_t i = home(sl.key);
        while (!(Traits::equal(slots_[i].key, Traits::empty()))) i = (i + 1) & mask_;
        slots_[i] = sl;
      }
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0, mask_ = 0;
  int shift_ = 64;
};

/// An edge key: two vertex ids, the smaller one in the high word (never all ones).
struct EdgeKeyTraits {
  static constexpr std::uint64_t empty() { return ~std::uint64_t{0}; }
  static std::uint64_t hash(std::uint64_t k) { return k * 0x9E3779B97F4A7C15ull; }
  static bool equal(std::uint64_t a, std::uint64_t b) { return a == b; }
};
/// Edge key -> subsegment index.
using EdgeIndex = OpenIndex<std::uint64_t, std::uint32_t, EdgeKeyTraits>;

/// TriKey (mesh/keys.hpp) never holds three times the largest id.
struct TriKeyTraits {
  static constexpr TriKey empty() { return {~0u, ~0u, ~0u}; }
  static std::uint64_t hash(const TriKey& k) {
    std::uint64_t h = (std::uint64_t(k[0]) << 32 | k[1]) * 0x9E3779B97F4A7C15ull;
    h ^= h >> 29;
    h = (h ^ k[2]) * 0xBF58476D1CE4E5B9ull;
    return h ^ (h >> 31);
  }
  /// Word by word (std::array's == compiles to a call of memcmp).
  static bool equal(const TriKey& a, const TriKey& b) {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }
};
/// Sorted vertex triple -> surface triangle index.
using TriangleIndex = OpenIndex<TriKey, std::uint32_t, TriKeyTraits>;

/// An edge within one facet.
struct EdgeFacetKey {
  std::uint64_t edge = ~std::uint64_t{0};
  std::uint32_t facet = ~0u;
  bool operator==(const EdgeFacetKey& o) const { return edge == o.edge && facet == o.facet; }
};
struct EdgeFacetTraits {
  static constexpr EdgeFacetKey empty() { return {~std::uint64_t{0}, ~0u}; }
  static std::uint64_t hash(const EdgeFacetKey& k) {
    std::uint64_t h = k.edge * 0x9E3779B97F4A7C15ull;
    h ^= h >> 29;
    h = (h ^ k.facet) * 0xBF58476D1CE4E5B9ull;
    return h ^ (h >> 31);
  }
  static bool equal(const EdgeFacetKey& a, const EdgeFacetKey& b) { return a == b; }
};
/// (edge, facet) -> the facet's triangles at that edge (at most two).
using EdgeFacetIndex = OpenIndex<EdgeFacetKey, std::array<std::uint32_t, 2>, EdgeFacetTraits>;

/// TetKey (mesh/keys.hpp) never holds four times the largest id.
struct TetKeyTraits {
  static constexpr TetKey empty() { return {~0u, ~0u, ~0u, ~0u}; }
  static std::uint64_t hash(const TetKey& k) {
    std::uint64_t h = (std::uint64_t(k[0]) << 32 | k[1]) * 0x9E3779B97F4A7C15ull;
    h ^= h >> 29;
    h = (h ^ (std::uint64_t(k[2]) << 32 | k[3])) * 0xBF58476D1CE4E5B9ull;
    return h ^ (h >> 31);
  }
  static bool equal(const TetKey& a, const TetKey& b) {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2] && a[3] == b[3];
  }
};
/// Sorted vertex quadruple -> an index (the refiner's reasons for bad tets it left).
using TetIndex = OpenIndex<TetKey, std::uint32_t, TetKeyTraits>;

}  // namespace delmesh::refine_detail
