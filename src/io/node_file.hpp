#pragma once
/// \file
/// The .node reader with the file's first index, which the matching .ele numbering follows.

#include <cstdint>
#include <string>
#include <vector>

namespace delmesh::io::detail {

/// Coordinates of a TetGen .node file; `first_index` receives its first point index (0 or 1).
std::vector<double> read_node_file(const std::string& path, std::uint64_t& first_index);

}  // namespace delmesh::io::detail
