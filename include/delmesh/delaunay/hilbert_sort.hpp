#pragma once
/// \file
/// Insertion order for incremental Delaunay construction: Biased Randomized Insertion Order
/// (BRIO; Amenta, Choi, Rote 2003, "Incremental constructions con BRIO") with a Hilbert curve
/// order inside each round, as in HXT (Marot, Pellerin, Remacle 2018). Also detects exact
/// duplicates, which the sort makes adjacent.

#include <cstdint>
#include <span>
#include <vector>

#include "delmesh/mesh/tet_mesh.hpp"

namespace delmesh {

/// Bits per axis of the grid the points are quantised to (the bounding box's longest side is
/// split into 2^kHilbertBits cells, so cells are cubes and the curve stays isotropic).
inline constexpr int kHilbertBits = 19;

/// Index of grid point (x,y,z), each < 2^bits, along the 3D Hilbert curve of order `bits`
/// (Skilling 2004, "Programming the Hilbert curve": axes → transposed index → interleaving).
std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits);

struct SpatialOrder {
  /// The distinct points (the first copy of each, by input index), in insertion order.
  std::vector<VertexId> order;
  /// duplicate_of[i] = i for a distinct point, else the lowest input index with equal coordinates.
  std::vector<VertexId> duplicate_of;
  std::size_t num_duplicates = 0;
};

/// Order `xyz` (3 doubles per point, all finite) for insertion. With `brio`, points are dealt
/// into rounds of geometrically growing size (each next round about as large as all previous
/// ones together; the round of a point is drawn from a hash of its coordinates and `seed`, so
/// copies share a round) and sorted along the Hilbert curve within each round; without, the
/// distinct points keep input order. Cost: one bounding-box pass and an LSD radix sort.
SpatialOrder brio_hilbert_order(std::span<const double> xyz, std::uint64_t seed, bool brio = true);

}  // namespace delmesh
