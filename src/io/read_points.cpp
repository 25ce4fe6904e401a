/// Extension dispatch for the point-set readers.

#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/points.hpp"
#include "io/text.hpp"

namespace delmesh::io {

PointFormat point_format_for(const std::string& path) {
  const std::string ext = detail::extension_of(path);
  if (ext == ".node") return PointFormat::Node;
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv" || ext == ".pts") return PointFormat::Xyz;
  if (ext == ".ply") return PointFormat::Ply;
  throw ReadError(path, 0,
                  "unknown point format " +
                      (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                      "; expected .node, .xyz, .txt, .csv, .pts or .ply");
}

std::vector<double> read_points(const std::string& path) {
  switch (point_format_for(path)) {
    case PointFormat::Node:
      return read_node_points(path);
    case PointFormat::Xyz:
      return read_xyz_points(path);
    case PointFormat::Ply:
      return read_ply_points(path);
  }
  return {};
}

}  // namespace delmesh::io
