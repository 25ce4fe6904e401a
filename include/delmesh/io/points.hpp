#pragma once
/// \file
/// Point-set readers, one per format, and a dispatch on the file extension.
///
/// Every reader returns the coordinates as a flat array, 3 doubles per point ("#P by 3", row
/// major), in file order. Every coordinate is checked: non-finite values and values outside the
/// exact predicates' safe range (`geom::coordinate_in_range`) are rejected with a ReadError that
/// names the file, the line and the value.

#include <string>
#include <vector>

namespace delmesh::io {

/// The point-set formats delmesh reads.
enum class PointFormat {
  Node,  ///< TetGen .node
  Xyz,   ///< one point per line (.xyz, .txt, .csv), or qhull's input format (detected)
  Ply,   ///< PLY vertices, ascii or binary
};

/// The format for a path's extension (case-insensitive): .node; .xyz .txt .csv .pts; .ply.
/// Throws ReadError for any other extension.
PointFormat point_format_for(const std::string& path);

/// Read the points of `path` with the reader its extension selects.
std::vector<double> read_points(const std::string& path);

/// TetGen .node: a header `count dim #attributes #boundary-markers` (dim must be 3), then one
/// line `index x y z [attributes...] [marker]` per point; the first index is 0 or 1 and the rest
/// follow consecutively. `#` starts a comment; blank lines are skipped. Attributes and markers are
/// read and dropped.
std::vector<double> read_node_points(const std::string& path);

/// One point `x y z` per line, separated by blanks and/or commas (.csv); `#` starts a comment; a
/// first line without any number (a CSV header such as `x,y,z`) is skipped. Also reads qhull's
/// input format (first line: the dimension, 3, optionally followed by a comment; next: the point
/// count; then the coordinates), detected from the first line.
std::vector<double> read_xyz_points(const std::string& path);

/// The x, y, z properties of the `vertex` element of a PLY file (ascii, binary_little_endian or
/// binary_big_endian). Other properties and elements, lists included, are skipped.
std::vector<double> read_ply_points(const std::string& path);

}  // namespace delmesh::io
