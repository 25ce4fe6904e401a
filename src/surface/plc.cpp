#include "delmesh/surface/plc.hpp"

#include <cmath>
#include <limits>

#include "delmesh/error.hpp"

namespace delmesh {

namespace {

[[noreturn]] void invalid(const std::string& what) {
  throw Error(ErrorKind::InvalidInput, "invalid Plc: " + what);
}

void check_offsets(const std::vector<std::uint32_t>& offsets, std::size_t total, const char* name) {
  if (offsets.empty() || offsets.front() != 0) invalid(std::string(name) + " must start with 0");
  for (std::size_t i = 1; i < offsets.size(); ++i)
    if (offsets[i] < offsets[i - 1])
      invalid(std::string(name) + " decreases at " + std::to_string(i));
  if (offsets.back() != total)
    invalid(std::string(name) + " ends at " + std::to_string(offsets.back()) + ", expected " +
            std::to_string(total));
}

}  // namespace

void Plc::validate_indices() const {
  if (points.size() % 3 != 0) invalid("points.size() is not a multiple of 3");
  const std::size_t np = num_points();
  if (!point_markers.empty() && point_markers.size() != np)
    invalid("point_markers has " + std::to_string(point_markers.size()) + " entries for " +
            std::to_string(np) + " points");
  if (num_point_attributes < 0 ||
      point_attributes.size() != np * static_cast<std::size_t>(num_point_attributes))
    invalid("point_attributes does not have #P x num_point_attributes entries");
  check_offsets(polygon_offsets, polygon_vertices.size(), "polygon_offsets");
  if (facet_polygon_offsets.size() != facet_markers.size() + 1)
    invalid("facet_polygon_offsets must have #F+1 entries");
  check_offsets(facet_polygon_offsets, num_polygons(), "facet_polygon_offsets");
  if (facet_holes.size() % 3 != 0) invalid("facet_holes.size() is not a multiple of 3");
  if (facet_hole_offsets.size() != facet_markers.size() + 1)
    invalid("facet_hole_offsets must have #F+1 entries");
  check_offsets(facet_hole_offsets, facet_holes.size() / 3, "facet_hole_offsets");
  for (std::size_t q = 0; q < num_polygons(); ++q) {
    if (polygon_offsets[q + 1] == polygon_offsets[q])
      invalid("polygon " + std::to_string(q) + " has no vertices");
    for (std::uint32_t v : polygon(q))
      if (v >= np)
        invalid("polygon " + std::to_string(q) + " uses vertex " + std::to_string(v) + " of " +
                std::to_string(np));
  }
  if (segments.size() % 2 != 0) invalid("segments.size() is odd");
  for (std::size_t s = 0; s < segments.size(); ++s)
    if (segments[s] >= np) invalid("segment " + std::to_string(s / 2) + " uses a missing vertex");
  if (!segment_markers.empty() && segment_markers.size() != num_segments())
    invalid("segment_markers must have #S entries");
  if (holes.size() % 3 != 0) invalid("holes.size() is not a multiple of 3");
  if (extra_points.size() % 3 != 0) invalid("extra_points.size() is not a multiple of 3");
}

int region_id_from_attribute(double attribute, std::size_t number) {
  if (std::isfinite(attribute) && attribute == std::floor(attribute) &&
      attribute >= static_cast<double>(std::numeric_limits<int>::min()) &&
      attribute <= static_cast<double>(std::numeric_limits<int>::max()))
    return static_cast<int>(attribute);
  return static_cast<int>(number);
}

void append_plc(Plc& plc, const Plc& other, int facet_marker_offset) {
  const auto shift = static_cast<std::uint32_t>(plc.num_points());
  const bool markers = !plc.point_markers.empty() || !other.point_markers.empty();
  if (markers) {
    plc.point_markers.resize(plc.num_points(), 0);
    if (other.point_markers.empty())
      plc.point_markers.resize(plc.num_points() + other.num_points(), 0);
    else
      plc.point_markers.insert(plc.point_markers.end(), other.point_markers.begin(),
                               other.point_markers.end());
  }
  if (plc.num_points() == 0) plc.num_point_attributes = other.num_point_attributes;
  if (plc.num_point_attributes == other.num_point_attributes) {
    plc.point_attributes.insert(plc.point_attributes.end(), other.point_attributes.begin(),
                                other.point_attributes.end());
  } else {
    plc.num_point_attributes = 0;  // incompatible attribute sets: drop them
    plc.point_attributes.clear();
  }
  plc.points.insert(plc.points.end(), other.points.begin(), other.points.end());

  const auto poly_shift = static_cast<std::uint32_t>(plc.num_polygons());
  const auto vert_shift = static_cast<std::uint32_t>(plc.polygon_vertices.size());
  const auto hole_shift = static_cast<std::uint32_t>(plc.facet_holes.size() / 3);
  for (std::uint32_t v : other.polygon_vertices) plc.polygon_vertices.push_back(v + shift);
  for (std::size_t q = 1; q < other.polygon_offsets.size(); ++q)
    plc.polygon_offsets.push_back(other.polygon_offsets[q] + vert_shift);
  for (std::size_t f = 1; f < other.facet_polygon_offsets.size(); ++f)
    plc.facet_polygon_offsets.push_back(other.facet_polygon_offsets[f] + poly_shift);
  plc.facet_holes.insert(plc.facet_holes.end(), other.facet_holes.begin(), other.facet_holes.end());
  for (std::size_t f = 1; f < other.facet_hole_offsets.size(); ++f)
    plc.facet_hole_offsets.push_back(other.facet_hole_offsets[f] + hole_shift);
  for (int m : other.facet_markers) plc.facet_markers.push_back(m + facet_marker_offset);

  const bool seg_markers = !plc.segment_markers.empty() || !other.segment_markers.empty();
  if (seg_markers) plc.segment_markers.resize(plc.num_segments(), 0);
  for (std::uint32_t v : other.segments) plc.segments.push_back(v + shift);
  if (seg_markers) {
    if (other.segment_markers.empty())
      plc.segment_markers.resize(plc.num_segments(), 0);
    else
      plc.segment_markers.insert(plc.segment_markers.end(), other.segment_markers.begin(),
                                 other.segment_markers.end());
  }
  plc.holes.insert(plc.holes.end(), other.holes.begin(), other.holes.end());
  plc.regions.insert(plc.regions.end(), other.regions.begin(), other.regions.end());
  plc.extra_points.insert(plc.extra_points.end(), other.extra_points.begin(),
                          other.extra_points.end());
}

}  // namespace delmesh
