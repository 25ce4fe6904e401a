#include "refine/edge_index.hpp"

#include <gtest/gtest.h>

#include <cstdint>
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

}  // namespace
}  // namespace delmesh::refine_detail
