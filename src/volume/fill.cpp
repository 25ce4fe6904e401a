// Stage "fill" of mesh(): the insert fill (keep the classified tets of the conforming Delaunay
// tetrahedralization) and the front fill (grow the regions again from their oriented surface
// triangles with the advancing front), both finished by the same compaction (docs/volume.md).

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <utility>

#include "delmesh/front/advance_front.hpp"
#include "delmesh/front/regrid.hpp"
#include "delmesh/geom/measures.hpp"
#include "delmesh/mesh/traversal.hpp"
#include "mesh/stopwatch.hpp"
#include "volume/volume_detail.hpp"

namespace delmesh::volume_detail {
namespace {

/// Insert fill: the tetrahedralization itself, with every tet outside the regions deleted.
/// A face handle of the fill's mesh and the surface triangle on it.
using SurfaceFace = std::pair<FaceId, std::uint32_t>;

/// With `full`, a copy of the whole tetrahedralization goes there, the domain tets tagged with
/// their region and the others (ghosts included) with kOutsideRegionTag.
void insert_fill(TetMesh& dt, const Classification& c, TetMesh& out,
                 std::vector<SurfaceFace>& faces, TetMesh* full) {
  // Both sides of every surface triangle.
  faces.clear();
  faces.reserve(2 * c.triangle_face.size());
  for (std::size_t i = 0; i < c.triangle_face.size(); ++i) {
    const FaceId F = c.triangle_face[i];
    faces.push_back({F, static_cast<std::uint32_t>(i)});
    const FaceId G = dt.tet_adjacent[F];
    if (G != kNone) faces.push_back({G, static_cast<std::uint32_t>(i)});
  }
  if (full != nullptr) {
    *full = dt;
    full->tet_region.assign(full->num_tet_slots(), kOutsideRegionTag);
  }
  out = std::move(dt);
  const std::size_t slots = out.num_tet_slots();
  out.tet_region.assign(slots, 0);
  for (TetId t = 0; t < slots; ++t) {
    if (out.is_deleted(t)) continue;
    const std::uint32_t cell = c.tet_cell[t];
    if (c.cell_kind[cell] != CellKind::Region) {
      out.delete_tet(t);
      continue;
    }
    out.tet_region[t] = c.cell_region[cell];
    if (full != nullptr) full->tet_region[t] = c.cell_region[cell];
  }
}

/// Front fill: the same points and no tets; the surface triangles oriented into the regions
/// (the sides read off the classification) become ghost faces, filled by advance_front with the
/// vertices of the region tets as candidates. Regions spread from the surface sides.
///
/// advance_front closes a triangle given in both orientations at once (an empty region
/// between), so the two sides of an interface go to different calls: the region cells are
/// coloured greedily so that cells sharing a triangle differ, and each colour is one call. A
/// triangle with the same cell on both sides (a facet inside a region) is left out of the front;
/// the fill makes it a face anyway (it is a Delaunay face) and it is found afterwards.
void front_fill(const TetMesh& dt, std::span<const std::uint32_t> triangles,
                const Classification& c, TetMesh& out, std::vector<SurfaceFace>& faces) {
  out = TetMesh{};
  out.coords = dt.coords;
  const std::size_t nv = out.num_vertices();
  out.vertex_tet.assign(nv, kNone);
  const std::size_t ntri = triangles.size() / 3;
  const std::size_t ncells = c.cell_kind.size();
  auto is_region = [&](std::uint32_t k) { return c.cell_kind[k] == CellKind::Region; };

  // Greedy colouring of the region cells over the interface graph.
  std::vector<std::vector<std::uint32_t>> nbrs(ncells);
  for (std::size_t i = 0; i < ntri; ++i) {
    const auto& cells = c.triangle_cells[i];
    if (cells[0] != cells[1] && is_region(cells[0]) && is_region(cells[1])) {
      nbrs[cells[0]].push_back(cells[1]);
      nbrs[cells[1]].push_back(cells[0]);
    }
  }
  std::vector<std::uint32_t> colour(ncells, kNone);
  std::uint32_t ncolours = 0;
  for (std::uint32_t k = 0; k < ncells; ++k) {
    if (!is_region(k)) continue;
    std::vector<std::uint8_t> taken(ncolours + 1, 0);
    for (const std::uint32_t n : nbrs[k])
      if (colour[n] != kNone) taken[colour[n]] = 1;
    std::uint32_t col = 0;
    while (taken[col]) ++col;
    colour[k] = col;
    ncolours = std::max(ncolours, col + 1);
  }

  std::vector<FaceId> front;
  std::vector<std::uint32_t> front_tri, front_cell;
  std::vector<VertexId> front_triangles, candidates;
  std::vector<std::uint8_t> used(nv, 0);
  for (std::uint32_t col = 0; col < ncolours; ++col) {
    front_triangles.clear();
    for (std::size_t i = 0; i < ntri; ++i) {
      const VertexId a = triangles[3 * i], b = triangles[3 * i + 1], cc = triangles[3 * i + 2];
      const auto& cells = c.triangle_cells[i];
      if (cells[0] == cells[1]) continue;
      if (is_region(cells[1]) && colour[cells[1]] == col) {  // the normal points into cells[1]
        front_triangles.insert(front_triangles.end(), {a, b, cc});
        front_tri.push_back(static_cast<std::uint32_t>(i));
        front_cell.push_back(cells[1]);
      }
      if (is_region(cells[0]) && colour[cells[0]] == col) {
        front_triangles.insert(front_triangles.end(), {a, cc, b});
        front_tri.push_back(static_cast<std::uint32_t>(i));
        front_cell.push_back(cells[0]);
      }
    }
    candidates.clear();
    for (TetId t = 0; t < dt.num_tet_slots(); ++t) {
      if (dt.is_deleted(t)) continue;
      const std::uint32_t k = c.tet_cell[t];
      if (!is_region(k) || colour[k] != col) continue;
      for (int i = 0; i < 4; ++i) {
        const VertexId v = dt.vertex(t, i);
        if (used[v] != col + 1) {
          used[v] = static_cast<std::uint8_t>(col + 1);
          candidates.push_back(v);
        }
      }
    }
    std::sort(candidates.begin(), candidates.end());
    const std::vector<FaceId> part = ghost_front(out, front_triangles);
    front.insert(front.end(), part.begin(), part.end());
    try {
      advance_front(out, part, candidates);
    } catch (const FrontError& e) {
      throw MeshError(MeshError::Kind::Internal, std::string("front fill: ") + e.what());
    }
    if (col == 254)
      throw MeshError(MeshError::Kind::Internal, "front fill: more than 254 colours of cells");
  }

  // Cells from the surface sides: front tets of different cells are never linked (ghosts lie
  // between them), so a flood fill over real tets from each front face finds its cell.
  const std::size_t slots = out.num_tet_slots();
  std::vector<std::uint32_t> cell_of(slots, kNone);
  faces.clear();
  std::vector<std::array<FaceId, 2>> tri_faces(ntri, {kNone, kNone});
  std::vector<TetId> stack;
  for (std::size_t k = 0; k < front.size(); ++k) {
    const FaceId inner = out.tet_adjacent[front[k]];
    if (inner == kNone || out.is_ghost(inner >> 2))
      throw MeshError(MeshError::Kind::Internal, "front fill: front face of surface triangle " +
                                                     std::to_string(front_tri[k]) + " left open");
    faces.push_back({inner, front_tri[k]});
    auto& tf = tri_faces[front_tri[k]];
    (tf[0] == kNone ? tf[0] : tf[1]) = inner;
    const TetId r = inner >> 2;
    if (cell_of[r] == front_cell[k]) continue;
    if (cell_of[r] != kNone)
      throw MeshError(MeshError::Kind::Internal,
                      "front fill: tet " + std::to_string(r) + " reached from two cells");
    cell_of[r] = front_cell[k];
    stack.assign(1, r);
    while (!stack.empty()) {
      const TetId t = stack.back();
      stack.pop_back();
      for (int f = 0; f < 4; ++f) {
        const FaceId n = out.adjacent(t, f);
        if (n == kNone || out.is_ghost(n >> 2)) continue;
        const TetId u = n >> 2;
        if (cell_of[u] == front_cell[k]) continue;
        if (cell_of[u] != kNone)
          throw MeshError(MeshError::Kind::Internal,
                          "front fill: tet " + std::to_string(u) + " reached from two cells");
        cell_of[u] = front_cell[k];
        stack.push_back(u);
      }
    }
  }
  out.tet_region.assign(slots, 0);
  for (TetId t = 0; t < slots; ++t) {
    if (out.is_deleted(t)) continue;
    if (out.is_ghost(t)) {
      out.delete_tet(t);
      continue;
    }
    if (cell_of[t] == kNone)
      throw MeshError(MeshError::Kind::Internal,
                      "front fill: tet " + std::to_string(t) + " touches no surface triangle");
    out.tet_region[t] = c.cell_region[cell_of[t]];
  }
  // Interfaces: the tets on the two sides of a surface triangle face each other directly.
  for (const auto& tf : tri_faces)
    if (tf[1] != kNone)
      out.link(tf[0] >> 2, static_cast<int>(tf[0] & 3), tf[1] >> 2, static_cast<int>(tf[1] & 3));
  // Triangles inside one cell: faces of the fill, found in the stars.
  std::vector<TetId> scratch, seen;
  for (std::size_t i = 0; i < ntri; ++i) {
    const auto& cells = c.triangle_cells[i];
    if (cells[0] != cells[1] || !is_region(cells[0])) continue;
    const FaceId F =
        find_face(out, triangles[3 * i], triangles[3 * i + 1], triangles[3 * i + 2], scratch, seen);
    if (F == kNone || out.is_deleted(F >> 2))
      throw MeshError(MeshError::Kind::Internal, "front fill: surface triangle " +
                                                     std::to_string(i) +
                                                     " inside a region is no face of the fill");
    faces.push_back({F, static_cast<std::uint32_t>(i)});
    if (out.tet_adjacent[F] != kNone)
      faces.push_back({out.tet_adjacent[F], static_cast<std::uint32_t>(i)});
  }
}

/// Whether some tet of the star of a (its tets around a, from a's vertex hint) has the vertex
/// b: a search of the star that stops at the first such tet. `stack` and `seen` are scratch;
/// kTetMarked is cleared.
bool has_edge(TetMesh& m, VertexId a, VertexId b, std::vector<TetId>& stack,
              std::vector<TetId>& seen) {
  if (a >= m.vertex_tet.size()) return false;
  const TetId h = m.vertex_tet[a];
  if (h == kNone || m.is_deleted(h) || local_index(m, h, a) < 0) return false;
  const TetId at = marked_search(
      m, h, [&](TetId t) { return local_index(m, t, b) >= 0; },
      [&](TetId t, int f) {
        // the face opposite a does not hold it
        return m.vertex(t, f) == a ? SearchStep::Skip : SearchStep::Cross;
      },
      stack, seen);
  return at != kNone;
}

/// Shared end of both fills: open the faces towards deleted tets, compact the tets, keep only
/// the used vertices (in their order), and fill the result's arrays.
void finish(TetMesh& m, std::vector<SurfaceFace>& faces, const ConformingSurface& s,
            const Classification& c, const InputMaps& maps, MeshResult& res) {
  const std::size_t slots = m.num_tet_slots();
  for (TetId t = 0; t < slots; ++t) {
    if (m.is_deleted(t)) continue;
    for (int f = 0; f < 4; ++f) {
      FaceId& a = m.tet_adjacent[4 * std::size_t(t) + f];
      if (a != kNone && m.is_deleted(a >> 2)) a = kNone;
    }
  }
  // The surface faces of the kept tets, renumbered as TetMesh::compact numbers the tets (live
  // slots, in slot order). A face listed twice keeps its last entry, as if written in turn into
  // a table over all faces.
  std::stable_sort(faces.begin(), faces.end(),
                   [](const SurfaceFace& x, const SurfaceFace& y) { return x.first < y.first; });
  {
    std::size_t k = 0, kept = 0;
    TetId next = 0;
    for (TetId t = 0; t < slots && k < faces.size(); ++t) {
      const bool live = !m.is_deleted(t);
      for (; k < faces.size() && (faces[k].first >> 2) == t; ++k) {
        if (!live || (k + 1 < faces.size() && faces[k + 1].first == faces[k].first)) continue;
        const SurfaceFace renumbered{4 * next + (faces[k].first & 3), faces[k].second};
        faces[kept++] = renumbered;
      }
      next += live;
    }
    faces.resize(kept);
  }
  m.compact();

  const std::size_t nv = m.num_vertices();
  std::vector<VertexId> new_id(nv, kNone);
  for (const VertexId v : m.tet_vertices) new_id[v] = 0;
  VertexId nused = 0;
  for (std::size_t v = 0; v < nv; ++v)
    if (new_id[v] != kNone) new_id[v] = nused++;
  std::vector<double> coords(3 * std::size_t(nused));
  for (std::size_t v = 0; v < nv; ++v)
    if (new_id[v] != kNone)
      std::copy_n(m.coords.data() + 3 * v, 3, coords.data() + 3 * std::size_t(new_id[v]));
  m.coords = std::move(coords);
  m.vertex_tet.assign(nused, kNone);
  for (std::size_t i = 0; i < m.tet_vertices.size(); ++i) {
    VertexId& v = m.tet_vertices[i];
    v = new_id[v];
    m.vertex_tet[v] = static_cast<TetId>(i / 4);
  }

  res.face_marker.assign(4 * std::size_t(m.num_tet_slots()), kNoFaceMarker);
  for (const auto& [h, i] : faces)
    res.face_marker[h] = maps.caller_facet_marker[maps.caller_facet[s.triangle_facet[i]]];

  res.surface_triangles.clear();
  res.surface_facet.clear();
  const std::size_t ntri = s.triangles.size() / 3;
  for (std::size_t i = 0; i < ntri; ++i) {
    const auto& cells = c.triangle_cells[i];
    if (c.cell_kind[cells[0]] != CellKind::Region && c.cell_kind[cells[1]] != CellKind::Region)
      continue;
    for (int k = 0; k < 3; ++k) res.surface_triangles.push_back(new_id[s.triangles[3 * i + k]]);
    res.surface_facet.push_back(maps.caller_facet[s.triangle_facet[i]]);
  }

  res.input_vertex.assign(maps.caller_point.size(), kNone);
  for (std::size_t i = 0; i < maps.caller_point.size(); ++i)
    res.input_vertex[i] = new_id[maps.caller_point[i]];
  res.extra_vertex.assign(s.extra_vertex.size(), kNone);
  std::size_t extra_used = 0;
  for (std::size_t e = 0; e < s.extra_vertex.size(); ++e) {
    res.extra_vertex[e] = new_id[s.extra_vertex[e]];
    extra_used += res.extra_vertex[e] != kNone;
  }
  // Feature subsegments that are edges of the mesh (the conforming surface makes every one an
  // edge of the tetrahedralization; those outside the regions are dropped with their tets).
  res.segments.clear();
  std::vector<TetId> stack, seen;
  for (std::size_t i = 0; 2 * i < s.segments.size(); ++i) {
    VertexId a = new_id[s.segments[2 * i]], b = new_id[s.segments[2 * i + 1]];
    if (a == kNone || b == kNone) continue;
    if (!has_edge(m, a, b, stack, seen)) continue;
    if (a > b) std::swap(a, b);
    res.segments.push_back(a);
    res.segments.push_back(b);
  }

  std::map<int, RegionSummary> regions;
  for (std::uint32_t k = 0; k < c.cell_kind.size(); ++k) {
    if (c.cell_kind[k] != CellKind::Region) continue;
    const int id = c.cell_region[k];
    if (regions.count(id)) continue;
    RegionSummary& r = regions[id];
    r.id = id;
    r.attribute = c.cell_attribute[k];
    r.max_volume = c.cell_max_volume[k];
  }
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    RegionSummary& r = regions[m.tet_region[t]];
    ++r.tets;
    r.volume += geom::tet_signed_volume(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                        m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
  }
  res.regions.clear();
  for (auto& [id, r] : regions)
    if (r.tets > 0) res.regions.push_back(r);

  res.stats.extra_points = s.extra_vertex.size();
  res.stats.extra_points_used = extra_used;
  res.stats.segment_steiner = s.stats.segment_splits;
  res.stats.facet_steiner = s.stats.facet_splits;
  res.stats.surface_triangles = ntri;
  res.stats.delaunay_rounds = s.stats.rounds;
  res.stats.max_surface_deviation = s.stats.max_deviation;
  res.stats.vertices = m.num_vertices();
  res.stats.tets = m.num_tet_slots();
}

}  // namespace

void classify_and_fill(ConformingSurface& s, const Plc& plc, const InputMaps& maps,
                       const MeshOptions& options, MeshResult& res) {
  auto t0 = std::chrono::steady_clock::now();
  if (options.progress) options.progress("classify", 0, 0);
  std::vector<std::uint32_t> caller_facet(s.triangle_facet.size());
  for (std::size_t i = 0; i < caller_facet.size(); ++i)
    caller_facet[i] = maps.caller_facet[s.triangle_facet[i]];
  TetMesh& dt = s.delaunay.mesh;
  Classification c = classify(dt, s.triangles, caller_facet, plc, s.triangle_face);
  res.warnings.insert(res.warnings.end(), c.warnings.begin(), c.warnings.end());
  if (std::none_of(c.cell_kind.begin(), c.cell_kind.end(),
                   [](CellKind k) { return k == CellKind::Region; }))
    throw MeshError(MeshError::Kind::Empty,
                    "no region to mesh: every cell bounded by the surface is outside or a hole");
  res.stats.classify_seconds = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  if (options.progress) options.progress("fill", 0, 0);
  std::vector<SurfaceFace> faces;
  TetMesh full;
  const bool keep_full = options.keep_full_triangulation && options.fill == FillMethod::Insert;
  if (options.fill == FillMethod::Front) {
    front_fill(dt, s.triangles, c, res.mesh, faces);
  } else {
    insert_fill(dt, c, res.mesh, faces, keep_full ? &full : nullptr);
  }
  finish(res.mesh, faces, s, c, maps, res);
  if (options.progress) options.progress("fill", res.mesh.num_live_tets(), 0);
  // The whole tetrahedralization keeps the numbering of the mesh when finish() dropped no
  // vertex (none outside the regions, no duplicate point left out of the tetrahedralization):
  // compacted like the mesh, its domain tets come in the mesh's order.
  res.full_triangulation = TetMesh{};
  if (keep_full && full.num_vertices() == res.mesh.num_vertices()) {
    full.compact();
    res.full_triangulation = std::move(full);
  }
  if (res.mesh.num_tet_slots() == 0)
    throw MeshError(MeshError::Kind::Empty, "no region to mesh: the regions hold no tetrahedron");
  res.stats.fill_seconds = seconds_since(t0);
}

}  // namespace delmesh::volume_detail
