#pragma once
/// \file
/// A point as it is written in warnings and error messages. Not installed.

#include <cstdio>
#include <string>

namespace delmesh::geom {

/// "(x, y, z)" with every coordinate to 17 significant digits, so that the point a message
/// names can be typed back exactly.
inline std::string point_text(const double* p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", p[0], p[1], p[2]);
  return buf;
}

}  // namespace delmesh::geom
