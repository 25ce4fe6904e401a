/// Wavefront OBJ reader: geometric vertices `v x y z [w]` (w ignored) and faces `f` whose
/// corners are `i`, `i/t`, `i//n` or `i/t/n`; indices are 1-based, negative ones count back from
/// the last vertex read so far. Every other statement (vt, vn, g, o, s, usemtl, mtllib, l, ...)
/// is ignored. `#` starts a comment.

#include <string>
#include <vector>

#include "delmesh/io/read_plc.hpp"
#include "io/read_plc_util.hpp"

namespace delmesh::io {

Plc read_obj(const std::string& path) {
  const std::string text = detail::load_file(path);
  plc_detail::TokenLines in(path, text);
  Plc plc;
  std::vector<std::int64_t> loop;  // 1-based, resolved
  std::vector<std::uint32_t> face;
  std::vector<std::size_t> face_lines;  // line of each face, for late range errors
  std::vector<std::int64_t> raw;        // all face corners, 1-based
  std::vector<std::uint32_t> sizes;
  while (in.next()) {
    const std::string_view key = in[0];
    if (key == "v") {
      in.require_tokens(4, "`v x y z`");
      plc.add_point(in.coordinate(1), in.coordinate(2), in.coordinate(3));
    } else if (key == "f") {
      if (in.size() < 4)
        in.fail("a face needs at least 3 vertices, got " + std::to_string(in.size() - 1));
      for (std::size_t t = 1; t < in.size(); ++t) {
        std::string_view corner = in[t];
        corner = corner.substr(0, corner.find('/'));
        long long v = 0;
        auto [ptr, ec] = std::from_chars(corner.data(), corner.data() + corner.size(), v);
        if (corner.empty() || ec != std::errc() || ptr != corner.data() + corner.size() || v == 0)
          in.fail("expected a vertex reference `i`, `i/t`, `i//n` or `i/t/n` with i != 0, got " +
                  detail::quote(in[t]));
        if (v < 0) {
          const auto n = static_cast<long long>(plc.num_points());
          // v < -n rather than -v > n: -v overflows for the most negative long long.
          if (v < -n)
            in.fail("relative vertex index " + std::to_string(v) +
                    " goes before the first vertex (" + std::to_string(n) + " read so far)");
          v = n + v + 1;
        }
        raw.push_back(v);
      }
      sizes.push_back(static_cast<std::uint32_t>(in.size() - 1));
      face_lines.push_back(in.line());
    }
  }
  std::size_t k = 0;
  const auto np = static_cast<std::int64_t>(plc.num_points());
  plc.facet_markers.reserve(sizes.size());
  for (std::size_t f = 0; f < sizes.size(); ++f) {
    face.clear();
    for (std::uint32_t j = 0; j < sizes[f]; ++j, ++k) {
      if (raw[k] > np)
        throw ReadError(path, face_lines[f],
                        "vertex index " + std::to_string(raw[k]) + " is out of range (" +
                            std::to_string(np) + " vertices)");
      face.push_back(static_cast<std::uint32_t>(raw[k] - 1));
    }
    plc.add_facet(face, 0);
  }
  return plc;
}

}  // namespace delmesh::io
