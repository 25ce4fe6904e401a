#pragma once
/// \file
/// Keys of edges, triangles and tets by their vertex ids, one definition for every layer
/// (hash maps, sorted lists, the refiner's indexes). Not installed.

#include <array>
#include <cstdint>
#include <utility>

#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

/// The key of the unordered edge {a, b}: the smaller id in the high word, so keys sort by
/// their smaller end first.
inline std::uint64_t edge_key(VertexId a, VertexId b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(a) << 32) | b;
}
/// The smaller end of edge key k.
inline VertexId edge_key_lo(std::uint64_t k) {
  return static_cast<VertexId>(k >> 32);
}
/// The larger end of edge key k.
inline VertexId edge_key_hi(std::uint64_t k) {
  return static_cast<VertexId>(k & 0xFFFFFFFFu);
}

/// Three vertex ids in increasing order: the key of a triangle whatever its orientation.
using TriKey = std::array<VertexId, 3>;
inline TriKey sorted_triple(VertexId a, VertexId b, VertexId c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

/// Four vertex ids in increasing order: the key of a tet whatever its orientation.
using TetKey = std::array<VertexId, 4>;
inline TetKey sorted_quad(VertexId a, VertexId b, VertexId c, VertexId d) {
  if (a > b) std::swap(a, b);
  if (c > d) std::swap(c, d);
  if (a > c) std::swap(a, c);
  if (b > d) std::swap(b, d);
  if (b > c) std::swap(b, c);
  return {a, b, c, d};
}

}  // namespace delmesh
