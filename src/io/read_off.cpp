/// OFF reader (Geomview's Object File Format): a header keyword OFF with optional prefixes
/// ST (texture), C (colour), N (normal) — the extra vertex values are ignored —, the counts
/// `#vertices #faces #edges` (on the header line or the next), one vertex `x y z ...` per line,
/// then one face `n v1 .. vn [colour]` per line, 0-based. `#` starts a comment.

#include <cmath>
#include <string>
#include <vector>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/io/read_plc.hpp"
#include "io/read_plc_util.hpp"

namespace delmesh::io {

Plc read_off(const std::string& path) {
  const std::string text = detail::load_file(path);
  plc_detail::TokenLines in(path, text);
  in.require_next("the OFF header");
  std::string_view key = in[0];
  std::string_view core = key;
  if (core.starts_with("ST")) core.remove_prefix(2);
  if (core.starts_with("C")) core.remove_prefix(1);
  if (core.starts_with("N")) core.remove_prefix(1);
  if (core.starts_with("4") || core.starts_with("n"))
    in.fail("only 3D OFF files are supported, got header " + detail::quote(key));
  if (core != "OFF")
    in.fail("expected the header OFF (or COFF, NOFF, CNOFF, STOFF), got " + detail::quote(key));
  std::size_t t = 1;
  if (in.size() == 1) {
    in.require_next("the counts `#vertices #faces #edges`");
    t = 0;
  }
  if (in.size() < t + 2) in.fail("expected the counts `#vertices #faces [#edges]`");
  const std::uint64_t nv = in.count(t, "the vertex count");
  const std::uint64_t nf = in.count(t + 1, "the face count");
  Plc plc;
  // Room for every announced item (capped by what the file can hold), triangles assumed: the
  // arrays grow in place instead of being copied into fresh memory as they double.
  plc.points.reserve(3 * in.reserve_hint(nv));
  plc.facet_markers.reserve(in.reserve_hint(nf));
  plc.facet_polygon_offsets.reserve(in.reserve_hint(nf) + 1);
  plc.facet_hole_offsets.reserve(in.reserve_hint(nf) + 1);
  plc.polygon_offsets.reserve(in.reserve_hint(nf) + 1);
  plc.polygon_vertices.reserve(3 * in.reserve_hint(nf));
  // The messages name the item; they are built only when something is wrong (the checks come
  // first, then the TokenLines call that throws with that message).
  auto vertex_name = [&](std::uint64_t i) {
    return "vertex " + std::to_string(i + 1) + " of " + std::to_string(nv);
  };
  // A valid coordinate is parsed once; anything else goes to TokenLines::coordinate, which
  // throws the reader's usual message.
  auto coordinate = [&](std::size_t k) {
    double x = 0;
    if (detail::parse_double(in[k], x) && std::isfinite(x) && geom::coordinate_in_range(x))
      return x;
    return in.coordinate(k);
  };
  for (std::uint64_t i = 0; i < nv; ++i) {
    if (!in.next()) in.require_next(vertex_name(i));
    if (in.size() < 3) in.require_tokens(3, "3 coordinates `x y z`");
    const double x = coordinate(0), y = coordinate(1), z = coordinate(2);
    plc.add_point(x, y, z);
  }
  auto face_name = [&](std::uint64_t f) {
    return "face " + std::to_string(f + 1) + " of " + std::to_string(nf);
  };
  std::vector<std::uint32_t> loop;
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!in.next()) in.require_next(face_name(f));
    std::uint64_t n = 0;
    if (!detail::parse_uint(in[0], n)) in.count(0, "the number of vertices of " + face_name(f));
    if (n < 3)
      in.fail(face_name(f) + " has " + std::to_string(n) + " vertices, expected at least 3");
    // n is as written (up to 2^64 - 1): compare without computing n + 1.
    if (n > in.size() - 1) {
      in.fail("expected " + std::to_string(n) + " vertex indices after the count, got " +
              std::to_string(in.size() - 1));
    }
    loop.clear();
    for (std::uint64_t k = 0; k < n; ++k)
      loop.push_back(plc_detail::vertex_index(in, 1 + k, 0, nv));
    plc.add_facet(loop, 0);
  }
  return plc;
}

}  // namespace delmesh::io
