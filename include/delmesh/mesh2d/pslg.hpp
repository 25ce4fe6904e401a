#pragma once
/// \file
/// Planar straight-line graph: the input of 2D triangulation, with the semantics of Triangle's
/// .poly files (Shewchuk 1996): vertices with boundary markers, segments with markers, hole
/// points (the triangles reachable from a hole point without crossing a segment are removed) and
/// regional attributes with optional area bounds (attached to the triangles reachable from the
/// region point without crossing a segment).

#include <cstdint>
#include <vector>

namespace delmesh::mesh2d {

/// Vertex index of the 2D layer; kNone marks "no vertex / no triangle".
using Index = std::uint32_t;
inline constexpr Index kNone = 0xFFFFFFFFu;

struct Region {
  double x = 0, y = 0;   ///< a point inside the region
  double attribute = 0;  ///< regional attribute given to the region's triangles
  double max_area = -1;  ///< area bound of the region's triangles; <= 0: none
};

struct Pslg {
  std::vector<double> points;        ///< 2 per vertex: x, y
  std::vector<int> point_markers;    ///< per vertex (may be empty: all 0)
  std::vector<Index> segments;       ///< 2 per segment: vertex indices
  std::vector<int> segment_markers;  ///< per segment (may be empty: all 1, Triangle's default)
  std::vector<double> holes;         ///< 2 per hole point
  std::vector<Region> regions;

  std::size_t num_points() const { return points.size() / 2; }
  std::size_t num_segments() const { return segments.size() / 2; }
  Index add_point(double x, double y, int marker = 0) {
    points.push_back(x);
    points.push_back(y);
    point_markers.resize(num_points() - 1, 0);
    point_markers.push_back(marker);
    return static_cast<Index>(num_points() - 1);
  }
  void add_segment(Index a, Index b, int marker = 1) {
    segment_markers.resize(num_segments(), 1);
    segments.push_back(a);
    segments.push_back(b);
    segment_markers.push_back(marker);
  }
};

}  // namespace delmesh::mesh2d
