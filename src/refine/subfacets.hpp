#pragma once
/// \file
/// The surface record of the refiner: every facet its own two-dimensional triangulation
/// (constrained by its subsegments), kept apart from the tetrahedralization and updated by
/// two-dimensional Bowyer–Watson when a point is inserted on it (docs/refine.md). Not installed.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "delmesh/volume/mesh.hpp"
#include "refine/edge_index.hpp"
#include "refine/subsegments.hpp"

namespace delmesh::refine_detail {

/// The surface triangles (subfacets) of MeshResult::surface_triangles and surface_facet, which
/// it appends to; a replaced triangle is marked dead and dropped at the end. Lookups: by the
/// sorted vertex triple, and the (at most two) triangles of a facet at an edge.
class Subfacets {
 public:
  explicit Subfacets(MeshResult& r) : r_(r) {}

  std::size_t size() const { return r_.surface_facet.size(); }
  const std::uint32_t* vertices(std::uint32_t ti) const {
    return &r_.surface_triangles[3 * std::size_t(ti)];
  }
  std::uint32_t facet(std::uint32_t ti) const { return r_.surface_facet[ti]; }
  /// The live triangle with the sorted vertices k, or kNone.
  std::uint32_t find(const TriKey& k) const {
    const std::uint32_t* ti = index_.find(k);
    return ti ? *ti : kNone;
  }
  /// The triangles of `facet` at edge `edge` (an edge key; kNone where there is none), or
  /// nullptr when the facet has no triangle there.
  const std::array<std::uint32_t, 2>* at_edge(std::uint64_t edge, std::uint32_t facet) const {
    return edges_.find(EdgeFacetKey{edge, facet});
  }
  /// The other triangle of ti's facet at its edge (u,v), or kNone.
  std::uint32_t neighbor(std::uint32_t ti, VertexId u, VertexId v) const;

  /// Indexes the triangles by their vertices (every one alive) and sizes `marker` to the
  /// facets' count (markers unset).
  void build_index();
  /// Indexes the triangles at their edges, every one present (`missing` cleared), and picks
  /// each facet's projection (`axis`).
  void build_edges();
  std::uint32_t add(VertexId u, VertexId v, VertexId w, std::uint32_t facet,
                    std::array<std::int32_t, 2> sides);
  /// Marks ti dead and drops it from the lookups. True when it was missing (the caller
  /// counts the missing ones).
  bool kill(std::uint32_t ti);

  /// p strictly inside the circumcircle of ti, in ti's plane.
  bool in_circumcircle(std::uint32_t ti, const double* p) const;
  /// p exactly on the circumcircle of ti, in ti's plane.
  bool on_circumcircle(std::uint32_t ti, const double* p) const;
  /// Walk in ti's facet (projected on its dominant plane) towards p. Returns the triangle
  /// whose closure holds p, or kNone with *crossed = the subsegment the walk would cross.
  std::uint32_t walk(std::uint32_t ti, const double* p, const Subsegments& segs,
                     std::uint64_t* crossed) const;

  std::vector<std::uint8_t> dead;
  std::vector<std::uint8_t> missing;  ///< alive but not a face of the tetrahedralization
  /// Per triangle: the region on the side where a tet lists it in the triangle's own cyclic
  /// order ([0]) and on the other side ([1]).
  std::vector<std::array<std::int32_t, 2>> sides;
  std::vector<int> marker;  ///< per facet: its face marker
  std::vector<int> axis;    ///< per facet: the coordinate dropped by its projection

 private:
  /// Records triangle ti (vertices v[0..2]) at its three edges in its facet.
  void link_edges(const VertexId* v, std::uint32_t facet, std::uint32_t ti);
  const double* pt(VertexId v) const { return r_.mesh.point(v); }

  MeshResult& r_;
  TriangleIndex index_;
  EdgeFacetIndex edges_;  ///< (edge, facet) -> the facet's triangles there
};

}  // namespace delmesh::refine_detail
