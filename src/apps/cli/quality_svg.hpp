#pragma once
/// \file
/// `delmesh quality MESH --svg FILE`: the two histograms of a quality report drawn as one
/// self-contained SVG document (no scripts, fonts or images from elsewhere), side by side:
/// the per-tet smallest dihedral angle in the report's 5-degree bins and the radius-edge ratio
/// in its bins. Every non-empty bin is one `<rect class="bar">` with its count written above it
/// and in its `<title>` (shown on hover); empty bins draw nothing.

#include <string>

#include "delmesh/mesh/quality.hpp"

namespace delmesh::cli {

/// The SVG text; `title` (e.g. the mesh file name) heads the picture, XML-escaped.
std::string quality_svg(const QualityReport& report, const std::string& title);

/// quality_svg written to `path` under a temporary name and renamed when complete, so `path`
/// holds either its previous content or the whole picture. Throws io::WriteError naming `path`.
void write_quality_svg(const QualityReport& report, const std::string& title,
                       const std::string& path);

}  // namespace delmesh::cli
