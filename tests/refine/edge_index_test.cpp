#include "refine/edge_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <random>
#include <unordered_map>
#include <vector>

namespace delmesh::refine_detail {
namespace {

std::uint64_t key(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

TEST(EdgeIndex, EmptyFindsNothing) {
  EdgeIndex m;
  EXPECT_EQ(m.find(key(1, 2)), nullptr);
  EXPECT_FALSE(m.count(key(1, 2)));
  EXPECT_THROW((void)m.at(key(1, 2)), std::out_of_range);
  m.erase(key(1, 2));  // no-op
  EXPECT_EQ(m.find(key(1, 2)), nullptr);
}

TEST(EdgeIndex, EmplaceKeepsTheFirstIndex) {
  EdgeIndex m;
  m.emplace(key(3, 7), 5);
  m.emplace(key(7, 3), 9);
  ASSERT_NE(m.find(key(3, 7)), nullptr);
  EXPECT_EQ(*m.find(key(3, 7)), 5u);
  m.erase(key(3, 7));
  EXPECT_FALSE(m.count(key(3, 7)));
}

// Random inserts, erases and lookups against std::unordered_map, with keys from a small vertex
// range so that probe runs are long and wrap around the end of the table (erase's backward
// shift across the wrap), and through several growths.
TEST(EdgeIndex, AgreesWithUnorderedMap) {
  for (std::uint32_t range : {40u, 300u, 5000u}) {
    EdgeIndex m;
    std::unordered_map<std::uint64_t, std::uint32_t> ref;
    std::mt19937_64 rng(range);
    std::uniform_int_distribution<std::uint32_t> vert(0, range - 1);
    std::vector<std::uint64_t> keys;
    for (int step = 0; step < 200000; ++step) {
      std::uint32_t a = vert(rng), b = vert(rng);
      if (a == b) continue;
      const std::uint64_t k = key(a, b);
      const int op = static_cast<int>(rng() % 10);
      if (op < 4) {
        const auto v = static_cast<std::uint32_t>(step);
        m.emplace(k, v);
        ref.emplace(k, v);
        keys.push_back(k);
      } else if (op < 7 && !keys.empty()) {
        const std::uint64_t e = keys[rng() % keys.size()];
        m.erase(e);
        ref.erase(e);
      } else {
        const std::uint32_t* got = m.find(k);
        const auto it = ref.find(k);
        ASSERT_EQ(got != nullptr, it != ref.end()) << "range " << range << " step " << step;
        if (got) {
          ASSERT_EQ(*got, it->second);
        }
      }
    }
    for (const auto& [k, v] : ref) {
      ASSERT_NE(m.find(k), nullptr);
      EXPECT_EQ(m.at(k), v);
    }
    for (std::uint64_t k : keys) {
      EXPECT_EQ(m.count(k), ref.count(k) != 0);
    }
  }
}

TriKey tri(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  TriKey k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

TEST(TriangleIndex, EmptyAndGhostKeys) {
  TriangleIndex m;
  EXPECT_EQ(m.find(tri(1, 2, 3)), nullptr);
  m.erase(tri(1, 2, 3));  // no-op
  // A ghost face's key holds 0xFFFFFFFE, next to the empty key of all ones.
  const std::uint32_t ghost = 0xFFFFFFFEu;
  m.emplace(tri(4, ghost, 2), 7);
  m.emplace(tri(2, 4, ghost), 8);  // the same key: keeps 7
  ASSERT_NE(m.find(tri(ghost, 2, 4)), nullptr);
  EXPECT_EQ(*m.find(tri(ghost, 2, 4)), 7u);
  EXPECT_EQ(m.size(), 1u);
  m.erase(tri(2, ghost, 4));
  EXPECT_TRUE(m.empty());
  EXPECT_FALSE(m.count(tri(2, 4, ghost)));
}

// Random inserts, erases and lookups of triangle keys against std::map, over a small vertex
// range (long probe runs, wrap-around, growth), as for the edge index.
TEST(TriangleIndex, AgreesWithMap) {
  for (std::uint32_t range : {12u, 60u, 2000u}) {
    TriangleIndex m;
    std::map<TriKey, std::uint32_t> ref;
    std::mt19937_64 rng(range + 1);
    std::uniform_int_distribution<std::uint32_t> vert(0, range - 1);
    std::vector<TriKey> keys;
    for (int step = 0; step < 100000; ++step) {
      const std::uint32_t a = vert(rng), b = vert(rng), c = vert(rng);
      if (a == b || b == c || a == c) continue;
      const TriKey k = tri(a, b, c);
      const int op = static_cast<int>(rng() % 10);
      if (op < 4) {
        const auto v = static_cast<std::uint32_t>(step);
        const auto [got, fresh] = m.try_emplace(k, v);
        const auto [it, ref_fresh] = ref.try_emplace(k, v);
        ASSERT_EQ(fresh, ref_fresh);
        ASSERT_EQ(*got, it->second);
        keys.push_back(k);
      } else if (op < 7 && !keys.empty()) {
        const TriKey e = keys[rng() % keys.size()];
        m.erase(e);
        ref.erase(e);
      } else {
        const std::uint32_t* got = m.find(k);
        const auto it = ref.find(k);
        ASSERT_EQ(got != nullptr, it != ref.end()) << "range " << range << " step " << step;
        if (got) {
          ASSERT_EQ(*got, it->second);
        }
      }
      ASSERT_EQ(m.size(), ref.size());
    }
    for (const auto& [k, v] : ref) {
      ASSERT_NE(m.find(k), nullptr);
      EXPECT_EQ(m.at(k), v);
    }
  }
}

// The (edge, facet) index as the refiner uses it: two triangle slots per key, filled by
// try_emplace and updated through the returned pointer, the key erased when both are empty;
// against std::map with the same updates.
TEST(EdgeFacetIndex, AgreesWithMap) {
  constexpr std::uint32_t kFree = 0xFFFFFFFFu;
  using Slots = std::array<std::uint32_t, 2>;
  EdgeFacetIndex m;
  std::map<std::pair<std::uint64_t, std::uint32_t>, Slots> ref;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::uint32_t> vert(0, 80), facet(0, 3);
  for (int step = 0; step < 200000; ++step) {
    const std::uint32_t a = vert(rng), b = vert(rng);
    if (a == b) continue;
    const EdgeFacetKey k{key(a, b), facet(rng)};
    const std::pair<std::uint64_t, std::uint32_t> rk{k.edge, k.facet};
    const auto tri_id = static_cast<std::uint32_t>(rng() % 1000);
    const int op = static_cast<int>(rng() % 3);
    if (op == 0) {
      Slots& s = *m.try_emplace(k, {kFree, kFree}).first;
      Slots& r = ref.try_emplace(rk, Slots{kFree, kFree}).first->second;
      for (Slots* x : {&s, &r}) {
        if ((*x)[0] == kFree) {
          (*x)[0] = tri_id;
        } else if ((*x)[1] == kFree) {
          (*x)[1] = tri_id;
        }
      }
    } else if (op == 1) {
      Slots* s = m.find(k);
      const auto it = ref.find(rk);
      ASSERT_EQ(s != nullptr, it != ref.end());
      if (s) {
        const std::uint32_t drop = (*s)[rng() % 2];
        for (Slots* x : {s, &it->second})
          for (std::uint32_t& t : *x)
            if (t == drop) t = kFree;
        if ((*s)[0] == kFree && (*s)[1] == kFree) {
          m.erase(k);
          ref.erase(it);
        }
      }
    } else {
      const Slots* s = m.find(k);
      const auto it = ref.find(rk);
      ASSERT_EQ(s != nullptr, it != ref.end()) << "step " << step;
      if (s) {
        ASSERT_EQ(*s, it->second);
      }
    }
    ASSERT_EQ(m.size(), ref.size());
  }
  for (const auto& [rk, v] : ref) {
    const Slots* s = m.find(EdgeFacetKey{rk.first, rk.second});
    ASSERT_NE(s, nullptr);
    EXPECT_EQ(*s, v);
  }
}

}  // namespace
}  // namespace delmesh::refine_detail
