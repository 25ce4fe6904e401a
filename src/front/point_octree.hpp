#pragma once
/// \file
/// Point-bucket octree: the point location structure of the advancing front (Fleischmann &
/// Selberherr, "A New Approach to Fully Unstructured Three-dimensional Delaunay Mesh Generation
/// with Improved Element Quality": "We use a point bucket octree which allows us to quickly find
/// all points within a given region").
///
/// The tree is built once over a fixed point set. Each leaf (bucket) holds at most
/// `bucket_size` points, except at the depth limit (many coincident points). Points are copied
/// into leaf order, so scanning a bucket reads contiguous memory. Every node stores the *tight*
/// bounding box of the points below it, which prunes better than a cell box, and splits at that
/// box's centre, so clustered points get no empty levels.
///
///     node ──► children: only the non-empty octants, stored contiguously in octant order;
///              octant code o = (x >= mid.x) | (y >= mid.y) << 1 | (z >= mid.z) << 2,
///              child of octant o = first_child + popcount(mask & ((1 << o) - 1)).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

class PointOctree {
 public:
  /// Tight bounding box of a node's points, rounded outwards to float: the searches read the
  /// boxes of all children of a node, so they are kept small and contiguous.
  struct Box {
    float lo[3];
    float hi[3];
  };
  struct Node {
    float mid[3];             ///< split point: centre of the tight box
    std::uint32_t begin = 0;  ///< points [begin, end) in leaf order
    std::uint32_t end = 0;
    std::uint32_t first_child = kNone;  ///< kNone for a leaf
    std::uint8_t mask = 0;              ///< bit o set iff octant o has a child
    bool is_leaf() const { return first_child == kNone; }
    std::uint32_t child(int octant) const {
      return first_child +
             static_cast<std::uint32_t>(__builtin_popcount(unsigned(mask) & ((1u << octant) - 1u)));
    }
  };

  /// Leaves stop splitting below this depth even when over-full (coincident points).
  static constexpr int kMaxDepth = 40;

  PointOctree() = default;
  /// Build over the points `ids` of `coords` (3 doubles per vertex id). `bucket_size` >= 1.
  void build(std::span<const double> coords, std::span<const VertexId> ids,
             std::size_t bucket_size);

  bool empty() const { return ids_.empty(); }
  std::size_t size() const { return ids_.size(); }
  const std::vector<Node>& nodes() const { return nodes_; }
  /// boxes()[i] bounds the points of nodes()[i].
  const std::vector<Box>& boxes() const { return boxes_; }
  /// Coordinates in leaf order, 3 per point.
  const double* xyz(std::uint32_t i) const { return xyz_.data() + 3 * std::size_t(i); }
  VertexId id(std::uint32_t i) const { return ids_[i]; }
  std::size_t num_leaves() const;
  /// Heap bytes held by the tree.
  std::size_t memory_bytes() const;

 private:
  void split(std::uint32_t node, int depth, std::size_t bucket_size);

  std::vector<Node> nodes_;
  std::vector<Box> boxes_;
  std::vector<double> xyz_;
  std::vector<VertexId> ids_;
  std::vector<double> scratch_xyz_;
  std::vector<VertexId> scratch_ids_;
};

}  // namespace delmesh
