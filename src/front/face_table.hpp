#pragma once
/// \file
/// Hash map from an unordered vertex triple to the open front face carrying it: how a new
/// tetrahedron's face finds the front face it closes against (the fronts merge).
/// Open addressing with linear probing and backward-shift deletion: no tombstones, so a long
/// fill with as many erases as inserts keeps short probe sequences.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"
#include "mesh/keys.hpp"

namespace delmesh::front_detail {

struct TripleKey {
  VertexId v[3];
  static TripleKey of(VertexId a, VertexId b, VertexId c) {
    const TriKey k = sorted_triple(a, b, c);
    return TripleKey{{k[0], k[1], k[2]}};
  }
  bool operator==(const TripleKey& o) const {
    return v[0] == o.v[0] && v[1] == o.v[1] && v[2] == o.v[2];
  }
};

class FaceTable {
 public:
  explicit FaceTable(std::size_t expected = 64) { rehash(capacity_for(expected)); }

  std::size_t size() const { return count_; }

  /// The face stored for `k`, or kNone.
  FaceId find(const TripleKey& k) const {
    for (std::size_t i = home(k);; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.face == kNone) return kNone;
      if (s.key == k) return s.face;
    }
  }

  /// Remove and return the face stored for `k`, or kNone when absent.
  FaceId take(const TripleKey& k) {
    for (std::size_t i = home(k);; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.face == kNone) return kNone;
      if (s.key == k) {
        const FaceId f = s.face;
        erase_at(i);
        return f;
      }
    }
  }

  /// Insert a key that is not present.
  void insert(const TripleKey& k, FaceId face) {
    if (2 * (count_ + 1) > slots_.size()) rehash(2 * slots_.size());
    std::size_t i = home(k);
    while (slots_[i].face != kNone) i = (i + 1) & mask_;
    slots_[i] = Slot{k, face};
    ++count_;
  }

  /// Every stored face (for error reports).
  template <class F>
  void for_each(F&& fn) const {
    for (const Slot& s : slots_)
      if (s.face != kNone) fn(s.face);
  }

 private:
  struct Slot {
    TripleKey key;
    FaceId face;
  };

  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n) c *= 2;
    return c;
  }
  std::size_t home(const TripleKey& k) const {
    std::uint64_t h = k.v[0] * 0x9E3779B97F4A7C15ull;
    h ^= (k.v[1] + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= (k.v[2] + 0x8CB92BA72F3D8DD7ull) * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    return static_cast<std::size_t>(h) & mask_;
  }
  void erase_at(std::size_t i) {
    // Backward shift: move later members of the probe run into the hole when their home slot
    // does not lie cyclically in (i, j].
    std::size_t j = i;
    for (;;) {
      j = (j + 1) & mask_;
      if (slots_[j].face == kNone) break;
      const std::size_t k = home(slots_[j].key);
      const bool stays = (i <= j) ? (i < k && k <= j) : (i < k || k <= j);
      if (stays) continue;
      slots_[i] = slots_[j];
      i = j;
    }
    slots_[i].face = kNone;
    --count_;
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(capacity, Slot{TripleKey{{0, 0, 0}}, kNone});
    mask_ = capacity - 1;
    count_ = 0;
    for (const Slot& s : old)
      if (s.face != kNone) insert(s.key, s.face);
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t count_ = 0;
};

}  // namespace delmesh::front_detail
