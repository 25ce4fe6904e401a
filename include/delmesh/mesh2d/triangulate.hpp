#pragma once
/// \file
/// Quality triangulation of a planar straight-line graph: exact constrained Delaunay
/// triangulation, optionally conforming Delaunay, and Delaunay refinement (Ruppert 1995, Chew
/// 1993, Shewchuk 2002) with Üngör's off-centres (2004) and the concentric-shell segment splits
/// and small-angle rule of Triangle, so that refinement terminates on any input and reports the
/// triangles it had to leave below the angle bound. docs/mesh2d.md.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/error.hpp"
#include "delmesh/mesh2d/pslg.hpp"

namespace delmesh::mesh2d {

struct Options2D {
  /// Quality refinement (Triangle -q): refine until every triangle's smallest angle is at least
  /// min_angle_degrees. Bounds up to ~34 degrees terminate in practice; > 60 is rejected.
  bool quality = false;
  double min_angle_degrees = 20.7;
  /// Largest triangle area (Triangle -a AREA); <= 0: none.
  double max_area = -1;
  /// Apply each region's own area bound (Triangle -a without a number).
  bool region_areas = false;
  /// Target edge length per input vertex (empty, or one per Pslg point; <= 0: none there). A
  /// triangle is split while its longest edge exceeds the mean target of its vertices; Steiner
  /// vertices take the target interpolated in the triangle they are inserted into.
  std::vector<double> vertex_sizes;
  /// Target edge length at a point (optional; evaluated at triangle centroids).
  std::function<double(double, double)> size;
  /// Conforming Delaunay (Triangle -D): split segments until every triangle is Delaunay.
  bool conforming_delaunay = false;
  /// Triangulate the convex hull: keep the triangles between the segments and the hull
  /// (Triangle -c). Without segments the convex hull is always kept.
  bool convex_hull = false;
  /// Use Üngör's off-centres instead of circumcentres (fewer triangles; Triangle's default).
  bool off_centers = true;
  /// Upper limit on Steiner points (Triangle -S); 0: automatic (50 x input size + 10^7).
  std::size_t max_steiner = 0;
};

/// Why refinement left a triangle below the angle bound.
enum class BadReason : std::uint8_t {
  SmallInputAngle,  ///< its shortest edge spans two segments meeting at an input vertex at a
                    ///< small angle (splitting it would never end)
  SteinerLimit,     ///< the Steiner budget ran out
  Precision,        ///< its split point would make an edge too short for double precision
};

struct Report2D {
  std::size_t input_vertices = 0;
  std::size_t duplicate_vertices = 0;  ///< exact duplicates merged onto the first copy
  std::size_t input_segments = 0;
  std::size_t segment_intersections = 0;  ///< vertices inserted where input segments cross
  std::size_t steiner_points = 0;         ///< vertices added by conforming/refinement
  std::size_t steiner_on_segments = 0;
  std::size_t triangles = 0;
  double min_angle_degrees = 0;  ///< over the output triangles
  double max_angle_degrees = 0;
  /// Triangles left below the bound, by reason (quality refinement only).
  std::size_t bad_small_input_angle = 0;
  std::size_t bad_steiner_limit = 0;
  std::size_t bad_precision = 0;
  /// Smallest angle between two input segments at a shared vertex (degrees; 180 if none).
  double smallest_input_angle_degrees = 180;
  double seconds_cdt = 0, seconds_refine = 0;
};

struct Mesh2D {
  std::vector<double> points;      ///< 2 per vertex; input vertices first, same order
  std::vector<int> point_markers;  ///< input marker; a segment's marker on segments; 0 inside
  std::vector<Index> triangles;    ///< 3 per triangle, counterclockwise
  std::vector<Index> neighbors;    ///< 3 per triangle: across the edge opposite vertex i; kNone
  std::vector<double> triangle_attributes;  ///< regional attribute per triangle (0 without regions)
  std::vector<int> triangle_regions;        ///< index into Pslg::regions per triangle; -1 for none
  std::vector<Index> segments;              ///< 2 per subsegment
  std::vector<int> segment_markers;         ///< per subsegment: its input segment's marker
  std::vector<double> holes;                ///< the input's hole points (for .poly output)
  Report2D report;

  std::size_t num_points() const { return points.size() / 2; }
  std::size_t num_triangles() const { return triangles.size() / 3; }
  std::size_t num_segments() const { return segments.size() / 2; }
};

/// Thrown for an input that cannot be triangulated (fewer than three points, all collinear:
/// ErrorKind::Degenerate; a segment naming a missing vertex, a coordinate out of range:
/// InvalidInput; bad options: InvalidArgument).
class Input2DError : public Error {
 public:
  explicit Input2DError(const std::string& what, ErrorKind kind = ErrorKind::InvalidInput)
      : Error(kind, what) {}
};

/// The whole job: CDT of the PSLG, holes and regions, optional conforming/quality refinement.
Mesh2D triangulate(const Pslg& pslg, const Options2D& options = {});

/// Delaunay triangulation of a point set (no segments), the fast path for benchmarks.
Mesh2D delaunay(const std::vector<double>& points);

}  // namespace delmesh::mesh2d
