/// TetGen .poly and .smesh readers (file formats: Si, "TetGen user's manual", §5.2.2 and
/// §5.2.3). A .poly/.smesh file has four parts: nodes, facets, volume holes, regions. The node
/// part may declare 0 nodes, in which case the nodes come from the .node file of the same base
/// name. The first node's index (0 or 1) sets the numbering of every index in the file.

#include <string>
#include <vector>

#include "delmesh/io/read_plc.hpp"
#include "io/read_plc_util.hpp"

namespace delmesh::io {

namespace {

using plc_detail::TokenLines;

/// Reads a node list (header + lines) into plc; returns the first index (0 or 1).
std::uint64_t read_nodes(TokenLines& in, Plc& plc, std::uint64_t count) {
  in.require_tokens(1, "the node count");
  std::uint64_t dim = in.size() > 1 ? in.count(1, "the dimension") : 3;
  if (dim != 3) in.fail("expected dimension 3, got " + std::to_string(dim));
  std::uint64_t nattr = in.size() > 2 ? in.count(2, "the number of attributes") : 0;
  std::uint64_t nmark = in.size() > 3 ? in.count(3, "the number of boundary markers (0 or 1)") : 0;
  if (nmark > 1) in.fail("expected 0 or 1 boundary markers, got " + std::to_string(nmark));
  if (nattr > 1000) in.fail("too many node attributes: " + std::to_string(nattr));
  plc.points.reserve(3 * in.reserve_hint(count));
  plc.num_point_attributes = static_cast<int>(nattr);
  std::uint64_t base = 0;
  const std::size_t want = 4 + nattr + nmark;
  for (std::uint64_t i = 0; i < count; ++i) {
    in.require_next("node " + std::to_string(i + 1) + " of " + std::to_string(count));
    in.require_tokens(want, std::to_string(want) + " values (index x y z" +
                                (nattr ? " attributes" : "") + (nmark ? " marker" : "") + ")");
    std::uint64_t index = in.count(0, "a node index");
    if (i == 0) {
      if (index > 1) in.fail("the first node index must be 0 or 1, got " + std::to_string(index));
      base = index;
    } else if (index != base + i) {
      in.fail("expected node index " + std::to_string(base + i) + ", got " + std::to_string(index));
    }
    plc.add_point(in.coordinate(1), in.coordinate(2), in.coordinate(3));
    for (std::uint64_t a = 0; a < nattr; ++a)
      plc.point_attributes.push_back(in.real(4 + a, "a node attribute"));
    if (nmark) plc.point_markers.push_back(in.marker(4 + nattr, "a boundary marker"));
  }
  return base;
}

std::string node_path_for(const std::string& path) {
  std::size_t slash = path.find_last_of('/');
  std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return path + ".node";
  return path.substr(0, dot) + ".node";
}

/// Part 1: nodes, from this file or the .node file next to it.
std::uint64_t read_node_part(TokenLines& in, Plc& plc, const std::string& path) {
  in.require_next("the node count line `#nodes 3 #attributes #markers`");
  std::uint64_t count = in.count(0, "the node count");
  if (count > 0) return read_nodes(in, plc, count);
  const std::string node_path = node_path_for(path);
  std::string text = detail::load_file(node_path);
  TokenLines nodes(node_path, text);
  nodes.require_next("the node count line `#nodes 3 #attributes #markers`");
  std::uint64_t n = nodes.count(0, "the node count");
  if (n == 0) nodes.fail("the .node file declares 0 nodes");
  return read_nodes(nodes, plc, n);
}

/// Reads n indices starting at token `first` (a long polygon may continue on the next lines).
void read_indices(TokenLines& in, std::size_t first, std::uint64_t n, std::uint64_t base,
                  std::size_t num_points, std::vector<std::uint32_t>& out) {
  out.clear();
  std::size_t t = first;
  while (out.size() < n) {
    if (t >= in.size()) {
      in.require_next(std::to_string(n - out.size()) + " more vertex indices");
      t = 0;
    }
    out.push_back(plc_detail::vertex_index(in, t++, base, num_points));
  }
}

/// Part 3: volume holes `i x y z`. Part 4: regions `i x y z attribute [max volume]`.
/// Both may be missing at the end of the file.
void read_holes_and_regions(TokenLines& in, Plc& plc) {
  if (!in.next()) return;
  std::uint64_t nholes = in.count(0, "the volume hole count");
  for (std::uint64_t i = 0; i < nholes; ++i) {
    in.require_next("volume hole " + std::to_string(i + 1) + " of " + std::to_string(nholes));
    in.require_tokens(4, "4 values (index x y z)");
    plc.holes.insert(plc.holes.end(), {in.coordinate(1), in.coordinate(2), in.coordinate(3)});
  }
  if (!in.next()) return;
  std::uint64_t nregions = in.count(0, "the region count");
  for (std::uint64_t i = 0; i < nregions; ++i) {
    in.require_next("region " + std::to_string(i + 1) + " of " + std::to_string(nregions));
    in.require_tokens(5, "5 or 6 values (index x y z attribute [max volume])");
    PlcRegion r;
    for (int k = 0; k < 3; ++k) r.point[k] = in.coordinate(1 + k);
    r.attribute = in.real(4, "a region attribute");
    r.id = region_id_from_attribute(r.attribute, i + 1);
    if (in.size() > 5) r.max_volume = in.real(5, "a maximum volume");
    if (r.max_volume == 0) r.max_volume = -1;  // TetGen writes 0 or -1 for "no bound"
    plc.regions.push_back(r);
  }
  if (in.next()) in.fail("unexpected data after the region list");
}

Plc read_tetgen(const std::string& path, bool smesh) {
  const std::string text = detail::load_file(path);
  TokenLines in(path, text);
  Plc plc;
  const std::uint64_t base = read_node_part(in, plc, path);
  const std::size_t np = plc.num_points();

  in.require_next("the facet count line `#facets [marker flag]`");
  std::uint64_t nfacets = in.count(0, "the facet count");
  const bool markers = in.size() > 1 && in.count(1, "the boundary marker flag (0 or 1)") != 0;
  std::vector<std::uint32_t> loop;
  for (std::uint64_t f = 0; f < nfacets; ++f) {
    const std::string which = "facet " + std::to_string(f + 1) + " of " + std::to_string(nfacets);
    in.require_next(which);
    if (smesh) {
      std::uint64_t n = in.count(0, "the number of vertices of " + which);
      if (n == 0) in.fail(which + " has no vertices");
      read_indices(in, 1, n, base, np, loop);
      // The marker, if any, follows the last index on the same line.
      int marker = 0;
      if (markers && in.size() == n + 2) marker = in.marker(n + 1, "a facet marker");
      plc.add_facet(loop, marker);
      continue;
    }
    std::uint64_t npoly = in.count(0, "the number of polygons of " + which);
    std::uint64_t nholes = in.size() > 1 ? in.count(1, "the number of holes of " + which) : 0;
    int marker = in.size() > 2 ? in.marker(2, "a facet marker") : 0;
    if (npoly == 0) in.fail(which + " has no polygons");
    plc.begin_facet(marker);
    for (std::uint64_t q = 0; q < npoly; ++q) {
      in.require_next("polygon " + std::to_string(q + 1) + " of " + which);
      std::uint64_t n = in.count(0, "the number of vertices of a polygon");
      if (n == 0) in.fail("polygon " + std::to_string(q + 1) + " of " + which + " has no vertices");
      read_indices(in, 1, n, base, np, loop);
      plc.add_polygon(loop);
    }
    for (std::uint64_t h = 0; h < nholes; ++h) {
      in.require_next("hole " + std::to_string(h + 1) + " of " + which);
      in.require_tokens(4, "4 values (index x y z)");
      plc.add_facet_hole(in.coordinate(1), in.coordinate(2), in.coordinate(3));
    }
  }
  read_holes_and_regions(in, plc);
  return plc;
}

}  // namespace

Plc read_poly(const std::string& path) {
  return read_tetgen(path, false);
}
Plc read_smesh(const std::string& path) {
  return read_tetgen(path, true);
}

}  // namespace delmesh::io
