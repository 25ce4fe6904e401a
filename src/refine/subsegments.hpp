#pragma once
/// \file
/// The subsegments of the refiner: the input's feature edges and the pieces they are split
/// into. Not installed.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"
#include "mesh/keys.hpp"
#include "refine/edge_index.hpp"

namespace delmesh::refine_detail {

/// Subsegment i is MeshResult::segments[2i], [2i+1] (smaller end first); a split kills it and
/// appends its two halves. Looked up by edge key (edge_key()).
struct Subsegments {
  /// Marks a vertex that has had more than two subsegments (an input corner) in `ends`.
  static constexpr VertexId kManyEnds = 0xFFFFFFFDu;

  EdgeIndex index;  ///< live subsegments: edge key -> subsegment
  /// Per vertex: the other ends of its live subsegments (kNone for none), or kManyEnds twice
  /// once it has had more than two: then `index` answers.
  std::vector<std::array<VertexId, 2>> ends;
  std::vector<std::uint8_t> dead;
  std::vector<std::uint8_t> missing;  ///< alive but not an edge of the tetrahedralization
  std::vector<std::vector<std::uint32_t>> facets;  ///< per subsegment: the facets around it

  /// Edge k is a live subsegment: read from the ends' lists, the index probed only when both
  /// ends have more than two.
  bool contains(std::uint64_t k) const {
    VertexId a = edge_key_lo(k), b = edge_key_hi(k);
    if (b >= ends.size()) return false;  // a is smaller; kGhost is beyond every vertex
    if (ends[a][0] == kManyEnds) std::swap(a, b);
    const std::array<VertexId, 2>& e = ends[a];
    if (e[0] == kManyEnds) return index.count(k) != 0;
    return e[0] == b || e[1] == b;
  }
  /// Records subsegment (a,b) in its ends' lists.
  void link_ends(VertexId a, VertexId b) {
    for (int i = 0; i < 2; ++i, std::swap(a, b)) {
      std::array<VertexId, 2>& e = ends[a];
      if (e[0] == kManyEnds) continue;
      if (e[0] == kNone)
        e[0] = b;
      else if (e[1] == kNone)
        e[1] = b;
      else
        e = {kManyEnds, kManyEnds};
    }
  }
  /// Removes subsegment (a,b) from its ends' lists.
  void unlink_ends(VertexId a, VertexId b) {
    for (int i = 0; i < 2; ++i, std::swap(a, b)) {
      std::array<VertexId, 2>& e = ends[a];
      if (e[0] == kManyEnds) continue;
      if (e[0] == b)
        e[0] = e[1], e[1] = kNone;
      else if (e[1] == b)
        e[1] = kNone;
    }
  }
};

}  // namespace delmesh::refine_detail
