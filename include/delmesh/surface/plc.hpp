#pragma once
/// \file
/// Plc: the boundary description delmesh meshes — a piecewise linear complex in TetGen's sense
/// (Si 2015, "TetGen, a Delaunay-based quality tetrahedral mesh generator", §2; Miller et al.
/// 1996 for the definition of a PLC).
///
/// A PLC is a set of points, of *facets* and of optional *segments*. A facet is a planar region
/// described by one or more polygons (vertex-index loops) that all lie in one plane; a polygon
/// of one vertex is an isolated point inside the facet, a polygon of two vertices a segment
/// inside it. Holes in a facet are marked by *facet hole points* lying in the facet's plane:
/// the part of the facet enclosed by polygon edges that contains a hole point is not part of
/// the facet. Every facet carries an integer marker that the mesh keeps on the boundary faces
/// it becomes. Volume holes are points inside the parts of space that are not meshed; regions
/// are points inside the parts that are, each with an attribute and an optional volume bound.
///
/// Storage is flat and index based (no per-facet heap objects):
///
///     points                 #P by 3, row major: point i is points[3i..3i+2]
///     point_markers          #P or empty
///     point_attributes       #P by num_point_attributes, row major (TetGen's node attributes)
///     polygon_vertices       the vertex indices of every polygon, concatenated
///     polygon_offsets        #Poly+1: polygon q is polygon_vertices[offsets[q] .. offsets[q+1])
///     facet_polygon_offsets  #F+1:    facet f owns polygons [fpo[f] .. fpo[f+1])
///     facet_holes            #H_f by 3: hole points of all facets, concatenated
///     facet_hole_offsets     #F+1:    facet f owns hole points [fho[f] .. fho[f+1])
///     facet_markers          #F
///     segments               #S by 2 (vertex indices), segment_markers #S or empty
///     holes                  #H by 3: volume hole points
///     regions                #R       PlcRegion records
///     extra_points           #E by 3: points to add to the mesh (TetGen's -i switch, .a.node)
///
/// All indices are 0-based (the readers convert 1-based files). Build a Plc with the `add_*`
/// helpers, which keep the offset arrays consistent, or fill the arrays directly and call
/// `validate_indices()`.

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"

namespace delmesh {

/// A region seed: the connected part of space around `point` (bounded by facets) is a region.
struct PlcRegion {
  double point[3] = {0, 0, 0};
  /// TetGen's region attribute, kept exactly as read (TetGen stores a double).
  double attribute = 0;
  /// The integer tag the mesh stores per tetrahedron: `attribute` when it is an integer that
  /// fits an int, otherwise the 1-based number of the region in the list.
  int id = 0;
  /// Upper bound on tetrahedron volume in this region; negative for none.
  double max_volume = -1;
};

struct Plc {
  // --- points ---------------------------------------------------------------------------------
  std::vector<double> points;            ///< #P by 3
  std::vector<int> point_markers;        ///< #P or empty
  int num_point_attributes = 0;          ///< columns of point_attributes
  std::vector<double> point_attributes;  ///< #P by num_point_attributes

  // --- facets ---------------------------------------------------------------------------------
  std::vector<std::uint32_t> polygon_vertices;          ///< concatenated polygon loops
  std::vector<std::uint32_t> polygon_offsets{0};        ///< #Poly+1
  std::vector<std::uint32_t> facet_polygon_offsets{0};  ///< #F+1, in polygons
  std::vector<double> facet_holes;                      ///< #H_f by 3
  std::vector<std::uint32_t> facet_hole_offsets{0};     ///< #F+1, in hole points
  std::vector<int> facet_markers;                       ///< #F

  // --- other constraints ----------------------------------------------------------------------
  std::vector<std::uint32_t> segments;  ///< #S by 2
  std::vector<int> segment_markers;     ///< #S or empty
  std::vector<double> holes;            ///< #H by 3, volume holes
  std::vector<PlcRegion> regions;       ///< #R
  std::vector<double> extra_points;     ///< #E by 3

  // --- sizes ----------------------------------------------------------------------------------
  std::size_t num_points() const { return points.size() / 3; }
  std::size_t num_facets() const { return facet_markers.size(); }
  std::size_t num_polygons() const { return polygon_offsets.size() - 1; }
  std::size_t num_segments() const { return segments.size() / 2; }
  std::size_t num_holes() const { return holes.size() / 3; }
  std::size_t num_extra_points() const { return extra_points.size() / 3; }
  bool empty() const { return points.empty() && facet_markers.empty(); }

  // --- access ---------------------------------------------------------------------------------
  const double* point(std::size_t i) const { return points.data() + 3 * i; }
  /// Vertex loop of polygon q.
  std::span<const std::uint32_t> polygon(std::size_t q) const {
    return {polygon_vertices.data() + polygon_offsets[q],
            polygon_vertices.data() + polygon_offsets[q + 1]};
  }
  std::size_t facet_first_polygon(std::size_t f) const { return facet_polygon_offsets[f]; }
  std::size_t facet_num_polygons(std::size_t f) const {
    return facet_polygon_offsets[f + 1] - facet_polygon_offsets[f];
  }
  std::size_t facet_num_holes(std::size_t f) const {
    return facet_hole_offsets[f + 1] - facet_hole_offsets[f];
  }
  const double* facet_hole(std::size_t f, std::size_t k) const {
    return facet_holes.data() + 3 * (facet_hole_offsets[f] + k);
  }

  // --- building -------------------------------------------------------------------------------
  /// Appends a point; returns its index.
  std::uint32_t add_point(double x, double y, double z) {
    points.insert(points.end(), {x, y, z});
    return static_cast<std::uint32_t>(num_points() - 1);
  }
  /// Starts a new facet with no polygons; the next add_polygon / add_facet_hole calls go to it.
  std::size_t begin_facet(int marker = 0) {
    facet_markers.push_back(marker);
    facet_polygon_offsets.push_back(facet_polygon_offsets.back());
    facet_hole_offsets.push_back(facet_hole_offsets.back());
    return num_facets() - 1;
  }
  /// Adds a polygon to the last facet (begin_facet must have been called).
  void add_polygon(std::span<const std::uint32_t> loop) {
    polygon_vertices.insert(polygon_vertices.end(), loop.begin(), loop.end());
    polygon_offsets.push_back(static_cast<std::uint32_t>(polygon_vertices.size()));
    ++facet_polygon_offsets.back();
  }
  void add_polygon(std::initializer_list<std::uint32_t> loop) {
    add_polygon(std::span<const std::uint32_t>(loop.begin(), loop.size()));
  }
  /// Adds a hole point to the last facet.
  void add_facet_hole(double x, double y, double z) {
    facet_holes.insert(facet_holes.end(), {x, y, z});
    ++facet_hole_offsets.back();
  }
  /// A facet made of one polygon.
  std::size_t add_facet(std::span<const std::uint32_t> loop, int marker = 0) {
    std::size_t f = begin_facet(marker);
    add_polygon(loop);
    return f;
  }
  std::size_t add_facet(std::initializer_list<std::uint32_t> loop, int marker = 0) {
    return add_facet(std::span<const std::uint32_t>(loop.begin(), loop.size()), marker);
  }
  std::size_t add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, int marker = 0) {
    return add_facet({a, b, c}, marker);
  }

  /// Throws delmesh::Error (InvalidInput) naming the first inconsistency: array sizes that do
  /// not match the shapes above, offsets that decrease, or a vertex index >= #P.
  void validate_indices() const;
};

/// Region id per PlcRegion::id's rule for the `number`-th (1-based) region.
int region_id_from_attribute(double attribute, std::size_t number);

/// Appends `other` to `plc`: points, facets (indices shifted), segments, holes, regions and
/// extra points. When `facet_marker_offset` is not 0 it is added to other's facet markers.
void append_plc(Plc& plc, const Plc& other, int facet_marker_offset = 0);

}  // namespace delmesh
