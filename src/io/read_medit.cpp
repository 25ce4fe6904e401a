/// Medit .mesh reader, ASCII (format: Frey, "MEDIT: an interactive mesh visualization
/// software", INRIA RT-0253, 2001; the libMeshb keyword list). The file is a free-format stream
/// of keywords, each followed by a count and that many records. This reader takes `Dimension`
/// (must be 3), `Vertices` (x y z ref; ref → point marker), `Triangles` (a b c ref) and
/// `Quadrilaterals` (a b c d ref; ref → facet marker), skips the other known sections (Edges,
/// Tetrahedra, Hexahedra, Corners, Ridges, Normals, ...) and stops at `End`. Keywords are
/// case-insensitive; indices are 1-based; `#` starts a comment.

#include <string>
#include <vector>

#include "delmesh/io/read_plc.hpp"
#include "io/medit_tokens.hpp"

namespace delmesh::io {

using detail::lower;
using detail::skipped_record_size;
using detail::TokenStream;

Plc read_medit(const std::string& path) {
  const std::string text = detail::load_file(path);
  TokenStream in(path, text);
  Plc plc;
  int dim = 0;
  std::string_view token;
  std::vector<std::uint32_t> loop;
  while (in.next(token)) {
    const std::string key = lower(token);
    if (key == "end") break;
    if (key == "meshversionformatted") {
      in.count("the mesh version");
    } else if (key == "dimension") {
      std::uint64_t d = in.count("the dimension");
      if (d != 3) in.fail("expected Dimension 3, got " + std::to_string(d));
      dim = 3;
    } else if (key == "vertices") {
      if (dim != 3) in.fail("`Vertices` before `Dimension 3`");
      if (!plc.points.empty()) in.fail("a second `Vertices` section");
      const std::uint64_t n = in.count("the vertex count");
      plc.points.reserve(3 * in.reserve_hint(n));
      plc.point_markers.reserve(in.reserve_hint(n));
      for (std::uint64_t i = 0; i < n; ++i) {
        double x = in.coordinate(), y = in.coordinate(), z = in.coordinate();
        plc.add_point(x, y, z);
        plc.point_markers.push_back(in.marker("a vertex reference"));
      }
    } else if (key == "triangles" || key == "quadrilaterals") {
      const int corners = key == "triangles" ? 3 : 4;
      const std::uint64_t n = in.count("the " + key + " count");
      for (std::uint64_t i = 0; i < n; ++i) {
        loop.clear();
        for (int k = 0; k < corners; ++k) loop.push_back(in.vertex(plc.num_points()));
        plc.add_facet(loop, in.marker("a " + key.substr(0, key.size() - 1) + " reference"));
      }
    } else {
      const int size = skipped_record_size(key, dim == 0 ? 3 : dim, false);
      if (size == 0) in.fail("unknown or unsupported Medit keyword " + detail::quote(token));
      const std::uint64_t n = in.count("the " + key + " count");
      in.skip_reals(n * static_cast<std::uint64_t>(size));
    }
  }
  if (dim != 3) in.fail("no `Dimension 3` found");
  return plc;
}

}  // namespace delmesh::io
