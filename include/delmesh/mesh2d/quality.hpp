#pragma once
/// \file
/// Quality report of a 2D mesh: angles (smallest per triangle and all angles in 10-degree bins,
/// as Triangle's -V statistics), areas, edge lengths; and the histograms drawn as an SVG.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "delmesh/mesh2d/triangulate.hpp"

namespace delmesh::mesh2d {

struct Quality2D {
  std::size_t triangles = 0;
  double min_angle = 0, max_angle = 0;  ///< degrees, over all angles
  double min_area = 0, max_area = 0;
  double shortest_edge = 0, longest_edge = 0;
  std::array<std::size_t, 18> angle_histogram{};  ///< every angle, 10-degree bins
  std::array<std::size_t, 12>
      min_angle_histogram{};  ///< smallest angle per triangle, 5-degree bins (0-60)
  std::size_t below(
      double degrees) const;       ///< triangles whose smallest angle is below (needs mins)
  std::vector<double> min_angles;  ///< per triangle
};

Quality2D quality2d(const Mesh2D& mesh);

/// The two histograms side by side, one self-contained SVG document.
std::string quality2d_svg(const Quality2D& q, const std::string& title);
void write_quality2d_svg(const Quality2D& q, const std::string& title, const std::string& path);

}  // namespace delmesh::mesh2d
