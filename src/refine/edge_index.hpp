#pragma once
/// \file
/// A map from an edge key (two vertex ids, the smaller one in the high word) to a subsegment
/// index, for the refiner's lookups of subsegments among cavity edges.

#include <bit>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace delmesh::refine_detail {

/// Map from an edge key to a subsegment index: open addressing with linear probing in one
/// array (load at most 1/2) and backward-shift deletion, so a lookup is one probe sequence in
/// one cache line or two, where a node-based map costs two dependent misses.
class EdgeIndex {
 public:
  /// The index of edge k, or nullptr.
  const std::uint32_t* find(std::uint64_t k) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = home(k);; i = (i + 1) & mask_) {
      const Slot& sl = slots_[i];
      if (sl.key == k) return &sl.value;
      if (sl.key == kEmpty) return nullptr;
    }
  }
  bool count(std::uint64_t k) const { return find(k) != nullptr; }
  std::uint32_t at(std::uint64_t k) const {
    const std::uint32_t* v = find(k);
    if (!v) throw std::out_of_range("EdgeIndex::at: no such edge");
    return *v;
  }
  /// Adds k with index v; a key already there keeps its index (as std::unordered_map does).
  void emplace(std::uint64_t k, std::uint32_t v) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    std::size_t i = home(k);
    for (; slots_[i].key != kEmpty; i = (i + 1) & mask_)
      if (slots_[i].key == k) return;
    slots_[i] = {k, v};
    ++size_;
  }
  void erase(std::uint64_t k) {
    if (slots_.empty()) return;
    std::size_t i = home(k);
    while (slots_[i].key != k) {
      if (slots_[i].key == kEmpty) return;
      i = (i + 1) & mask_;
    }
    // Shift back the entries of the run after i whose home is not between i and them.
    for (std::size_t j = (i + 1) & mask_; slots_[j].key != kEmpty; j = (j + 1) & mask_) {
      const std::size_t h = home(slots_[j].key);
      const bool stays = i <= j ? (i < h && h <= j) : (i < h || h <= j);
      if (!stays) {
        slots_[i] = slots_[j];
        i = j;
      }
    }
    slots_[i].key = kEmpty;
    --size_;
  }
  void reserve(std::size_t n) {
    while (2 * n > slots_.size()) grow();
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};  // no edge key (a < b)
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t value = 0;
  };
  std::size_t home(std::uint64_t k) const {
    return static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    const std::size_t cap = old.empty() ? 64 : 2 * old.size();
    slots_.assign(cap, Slot{});
    mask_ = cap - 1;
    shift_ = 64 - std::countr_zero(cap);
    for (const Slot& sl : old)
      if (sl.key != kEmpty) {
        std::size_t i = home(sl.key);
        while (slots_[i].key != kEmpty) i = (i + 1) & mask_;
        slots_[i] = sl;
      }
  }
  std::vector<Slot> slots_;
  std::size_t size_ = 0, mask_ = 0;
  int shift_ = 64;
};

}  // namespace delmesh::refine_detail
