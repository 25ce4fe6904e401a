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

/// Most bits per axis of the grid the points are quantised to (the bounding box's longest side
/// is split into 2^bits cells, so cells are cubes and the curve stays isotropic). Fewer are used
/// for fewer points: about 2^6 cells per axis more than the cube root of the point count, which
/// separates all but strongly clustered points and shortens the key (fewer radix passes).
inline constexpr int kHilbertBits = 19;

/// Index of grid point (x,y,z), each < 2^bits, along the 3D Hilbert curve of order `bits`
/// (Skilling 2004, "Programming the Hilbert curve": axes → transposed index → interleaving).
std::uint64_t hilbert_index_3d(std::uint32_t x, std::uint32_t y, std::uint32_t z, int bits);

struct SpatialOrder {
  /// The distinct points (the first copy of each, by input index) along the Hilbert curve; with
  /// `spatial_sort` off, in input order.
  std::vector<VertexId> order;
  /// Insertion sequence as positions into `order`: BRIO rounds, each round along the curve (so
  /// each round's positions increase). With `spatial_sort` off: 0, 1, 2, ...
  std::vector<std::uint32_t> insertion;
  /// duplicate_of[i] = i for a distinct point, else the lowest input index with equal coordinates.
  std::vector<VertexId> duplicate_of;
  std::size_t num_duplicates = 0;
};

/// Order `xyz` (3 doubles per point, all finite) for insertion. With `spatial_sort`, the
/// distinct points are sorted along the Hilbert curve, then dealt into BRIO rounds of
/// geometrically growing size (each next round about as large as all previous ones together;
/// the round of a point is drawn from a hash of its coordinates and `seed`); without, they keep
/// input order. Keeping the whole curve order in `order` lets a caller store the points in that
/// order, so points near in space are near in memory whatever their round. Cost: one
/// bounding-box pass, an LSD radix sort and a counting sort by round.
/// Throws InvalidInputError (delaunay.hpp) on non-finite coordinates and on coordinates outside
/// the range where the predicates are exact (geom::coordinate_in_range).
SpatialOrder brio_hilbert_order(std::span<const double> xyz, std::uint64_t seed,
                                bool spatial_sort = true);

}  // namespace delmesh
