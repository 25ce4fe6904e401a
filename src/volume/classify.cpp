// Stage "classify" of mesh(): the cells of space bounded by the surface triangles, found by
// flood fill over the tets of the conforming Delaunay tetrahedralization; holes and region
// seeds located with exact orient3d (docs/volume.md).

#include <algorithm>
#include <cstdio>
#include <string>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/traversal.hpp"
#include "geom/point_text.hpp"
#include "volume/volume_detail.hpp"

namespace delmesh::volume_detail {
using geom::point_text;

FaceId find_face(TetMesh& dt, VertexId a, VertexId b, VertexId c, std::vector<TetId>& stack,
                 std::vector<TetId>& seen) {
  const TetId start = a < dt.vertex_tet.size() ? dt.vertex_tet[a] : kNone;
  if (start == kNone || dt.is_deleted(start)) return kNone;
  FaceId found = kNone;
  int ia = -1;  // a's local number in the tet being looked at
  auto stop_at = [&](TetId t) {
    int hits = 0, other = -1;
    ia = -1;
    for (int i = 0; i < 4; ++i) {
      const VertexId v = dt.vertex(t, i);
      if (v == a) {
        ia = i;
      } else if (v == b || v == c) {
        ++hits;
      } else {
        other = i;
      }
    }
    // (ia < 0: a stale hint; cannot happen in a valid mesh)
    if (ia < 0 || hits != 2) return false;
    found = 4 * t + static_cast<FaceId>(other);
    return true;
  };
  auto at_face = [&](TetId t, int f) {
    if (ia < 0 || f == ia) return SearchStep::Skip;
    const FaceId n = dt.adjacent(t, f);
    return n != kNone && dt.is_deleted(n >> 2) ? SearchStep::Skip : SearchStep::Cross;
  };
  marked_search(dt, start, stop_at, at_face, stack, seen);
  return found;
}

namespace {

/// The surface triangles by their smallest vertex (CSR over the vertices): a face {a, b, c}
/// with a < b < c is looked up among the few triangles whose smallest vertex is a. Three words
/// per triangle and one per vertex, in place of a hash table at most half full.
class TriangleIndex {
 public:
  /// Indexes the triangles; `duplicate` is set to {j, i} for the first triangle i (in order)
  /// that repeats an earlier one j, else left alone.
  TriangleIndex(std::span<const std::uint32_t> triangles, std::size_t num_vertices,
                std::array<std::uint32_t, 2>& duplicate) {
    const std::size_t n = triangles.size() / 3;
    start_.assign(num_vertices + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      VertexId a = triangles[3 * i], b = triangles[3 * i + 1], c = triangles[3 * i + 2];
      sort3(a, b, c);
      ++start_[a + 1];
    }
    for (std::size_t v = 0; v < num_vertices; ++v) start_[v + 1] += start_[v];
    entries_.resize(n);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      VertexId a = triangles[3 * i], b = triangles[3 * i + 1], c = triangles[3 * i + 2];
      sort3(a, b, c);
      if (duplicate[0] == kNone) {
        const std::uint32_t j = find(a, b, c, fill[a]);
        if (j != kNone) duplicate = {j, static_cast<std::uint32_t>(i)};
      }
      entries_[fill[a]++] = {b, c, static_cast<std::uint32_t>(i)};
    }
  }
  /// The triangle {a, b, c} (any order), or kNone.
  std::uint32_t find(VertexId a, VertexId b, VertexId c) const {
    sort3(a, b, c);
    return find(a, b, c, start_[a + 1]);
  }

 private:
  struct Entry {
    VertexId b, c;
    std::uint32_t triangle;
  };
  static void sort3(VertexId& a, VertexId& b, VertexId& c) {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
  }
  /// Sorted a < b < c, among the entries of a before position `end`.
  std::uint32_t find(VertexId a, VertexId b, VertexId c, std::uint32_t end) const {
    for (std::uint32_t k = start_[a]; k < end; ++k)
      if (entries_[k].b == b && entries_[k].c == c) return entries_[k].triangle;
    return kNone;
  }
  std::vector<std::uint32_t> start_;
  std::vector<Entry> entries_;
};

/// The tets whose closure holds q: walk to one (visibility walk, exact orient3d), then collect
/// its neighbours across the faces whose plane holds q. A ghost stands for "beyond the hull".
std::vector<TetId> locate(const TetMesh& dt, const double* q, TetId start) {
  TetId t = start;
  std::uint32_t rng = 0x9e3779b9u;
  const std::size_t max_steps = 4 * dt.num_tet_slots() + 16;
  for (std::size_t step = 0;; ++step) {
    if (dt.is_ghost(t)) return {t};
    rng ^= rng << 13;
    rng ^= rng >> 17;
    rng ^= rng << 5;
    const int r = static_cast<int>(rng & 3);
    bool moved = false;
    for (int k = 0; k < 4 && !moved; ++k) {
      const int f = (r + k) & 3;
      const auto& fv = kFaceVertex[f];
      if (geom::orient3d(dt.point(dt.vertex(t, fv[0])), dt.point(dt.vertex(t, fv[1])),
                         dt.point(dt.vertex(t, fv[2])), q) == Sign::Positive) {
        const FaceId n = dt.adjacent(t, f);
        if (n == kNone) return {};
        t = n >> 2;
        moved = true;
      }
    }
    if (!moved) break;
    if (step > max_steps) {
      // The visibility walk terminates in a Delaunay tetrahedralization; this guards a
      // malformed input mesh only.
      return {};
    }
  }
  std::vector<TetId> out{t};
  for (std::size_t i = 0; i < out.size(); ++i) {
    const TetId u = out[i];
    if (dt.is_ghost(u)) continue;
    for (int f = 0; f < 4; ++f) {
      const auto& fv = kFaceVertex[f];
      if (geom::orient3d(dt.point(dt.vertex(u, fv[0])), dt.point(dt.vertex(u, fv[1])),
                         dt.point(dt.vertex(u, fv[2])), q) != Sign::Zero)
        continue;
      const FaceId n = dt.adjacent(u, f);
      if (n == kNone) continue;
      if (std::find(out.begin(), out.end(), n >> 2) == out.end()) out.push_back(n >> 2);
    }
  }
  return out;
}

std::array<VertexId, 4> sorted_quad(const TetMesh& dt, TetId t) {
  std::array<VertexId, 4> q{dt.vertex(t, 0), dt.vertex(t, 1), dt.vertex(t, 2), dt.vertex(t, 3)};
  std::sort(q.begin(), q.end());
  return q;
}

/// The cell a point belongs to. A point strictly inside a tet gets that tet's cell. A point on
/// a face, edge or vertex (the closure of several tets) gets, among those tets whose cell is
/// accepted by `accept`, the one with the lexicographically smallest sorted vertex quadruple;
/// when no such tet holds it, the cell of that rule over all tets holding it. kNone: no tet.
template <class Accept>
std::uint32_t cell_of_point(const TetMesh& dt, const Classification& c, const double* q,
                            TetId start, Accept accept, bool* on_surface) {
  const std::vector<TetId> tets = locate(dt, q, start);
  if (tets.empty()) return kNone;
  bool several = false;
  for (const TetId t : tets) several |= c.tet_cell[t] != c.tet_cell[tets[0]];
  if (on_surface) *on_surface = several;
  if (!several) return c.tet_cell[tets[0]];
  TetId best = kNone;
  for (int pass = 0; pass < 2 && best == kNone; ++pass) {
    for (const TetId t : tets) {
      if (pass == 0 && !accept(c.tet_cell[t])) continue;
      if (best == kNone || sorted_quad(dt, t) < sorted_quad(dt, best)) best = t;
    }
  }
  return c.tet_cell[best];
}

}  // namespace

Classification classify(TetMesh& dt, std::span<const std::uint32_t> triangles,
                        std::span<const std::uint32_t> triangle_facet, const Plc& plc,
                        std::span<const std::uint32_t> triangle_face) {
  Classification c;
  const std::size_t slots = dt.num_tet_slots();
  const std::size_t ntri = triangles.size() / 3;
  c.surface_faces.assign(slots, 0);
  c.tet_cell.assign(slots, kNone);
  auto mark = [&](FaceId h) {
    c.surface_faces[h >> 2] |= static_cast<std::uint8_t>(1u << (h & 3));
  };
  auto marked = [&](FaceId h) { return (c.surface_faces[h >> 2] >> (h & 3)) & 1u; };

  // Surface triangles onto the faces of the tetrahedralization (both sides): the triangles are
  // hashed by their sorted vertex triple and every face of a real tet is looked up once.
  std::vector<TetId> stack;
  std::vector<FaceId> tri_face(ntri, kNone);
  if (triangle_face.size() == ntri) {
    // The faces are known: the same entries as the lookup below makes.
    for (std::size_t i = 0; i < ntri; ++i) {
      const FaceId F = triangle_face[i];
      if (F == kNone || F >= 4 * slots || dt.is_deleted(F >> 2)) continue;  // reported below
      {
        const auto& fv = kFaceVertex[F & 3];
        const VertexId* v = &dt.tet_vertices[4 * std::size_t(F >> 2)];
        bool holds = true;
        for (int k = 0; k < 3; ++k) {
          const VertexId x = triangles[3 * i + k];
          holds = holds && (v[fv[0]] == x || v[fv[1]] == x || v[fv[2]] == x);
        }
        if (!holds) continue;
      }
      if (marked(F)) {
        // The earlier triangle on this face (from either side).
        std::size_t j = 0;
        while (j < i &&
               !(tri_face[j] == F || (tri_face[j] != kNone && dt.tet_adjacent[tri_face[j]] == F)))
          ++j;
        throw MeshError(MeshError::Kind::Surface, "surface triangles " + std::to_string(j) +
                                                      " and " + std::to_string(i) +
                                                      " are the same triangle");
      }
      mark(F);
      tri_face[i] = F;
      const FaceId G = dt.tet_adjacent[F];
      if (G != kNone) mark(G);
    }
  } else {
    std::array<std::uint32_t, 2> duplicate = {kNone, kNone};
    const TriangleIndex table(triangles, dt.num_vertices(), duplicate);
    if (duplicate[0] != kNone)
      throw MeshError(MeshError::Kind::Surface,
                      "surface triangles " + std::to_string(duplicate[0]) + " and " +
                          std::to_string(duplicate[1]) + " are the same triangle");
    for (TetId t = 0; t < slots; ++t) {
      if (dt.is_deleted(t) || dt.is_ghost(t)) continue;
      const VertexId* v = &dt.tet_vertices[4 * std::size_t(t)];
      for (int f = 0; f < 4; ++f) {
        // Each interior face once, from the tet with the smaller id.
        const FaceId nb = dt.tet_adjacent[4 * std::size_t(t) + f];
        if (nb != kNone && (nb >> 2) < t && !dt.is_ghost(nb >> 2)) continue;
        const auto& fv = kFaceVertex[f];
        const std::uint32_t i = table.find(v[fv[0]], v[fv[1]], v[fv[2]]);
        if (i == kNone) continue;
        const FaceId F = 4 * t + static_cast<FaceId>(f);
        mark(F);
        tri_face[i] = F;
        const FaceId G = dt.tet_adjacent[F];
        if (G != kNone) mark(G);
      }
    }
  }
  for (std::size_t i = 0; i < ntri; ++i)
    if (tri_face[i] == kNone)
      throw MeshError(
          MeshError::Kind::Surface,
          "surface triangle " + std::to_string(i) + " (" + std::to_string(triangles[3 * i]) + ", " +
              std::to_string(triangles[3 * i + 1]) + ", " + std::to_string(triangles[3 * i + 2]) +
              ") is not a face of the Delaunay tetrahedralization");

  // Flood fill.
  std::uint32_t ncells = 0;
  for (TetId s = 0; s < slots; ++s) {
    if (dt.is_deleted(s) || c.tet_cell[s] != kNone) continue;
    const std::uint32_t cell = ncells++;
    c.tet_cell[s] = cell;
    stack.clear();
    stack.push_back(s);
    while (!stack.empty()) {
      const TetId t = stack.back();
      stack.pop_back();
      if (c.outside_cell == kNone && dt.is_ghost(t)) c.outside_cell = cell;
      for (int f = 0; f < 4; ++f) {
        const std::size_t h = 4 * std::size_t(t) + f;
        if (marked(static_cast<FaceId>(h))) continue;
        const FaceId n = dt.tet_adjacent[h];
        if (n == kNone) continue;
        const TetId u = n >> 2;
        if (c.tet_cell[u] != kNone) continue;
        c.tet_cell[u] = cell;
        stack.push_back(u);
      }
    }
  }
  // A mesh not closed by ghosts: its open faces lead to an outside cell holding no tet.
  if (c.outside_cell == kNone) c.outside_cell = ncells++;
  c.cell_kind.assign(ncells, CellKind::Region);
  c.cell_kind[c.outside_cell] = CellKind::Outside;

  // Sides of every triangle: the tet whose face reads (a,b,c) in its outward order lies behind.
  c.triangle_cells.resize(ntri);
  for (std::size_t i = 0; i < ntri; ++i) {
    const FaceId F = tri_face[i];
    const TetId t = F >> 2;
    const auto& fv = kFaceVertex[F & 3];
    const VertexId a = triangles[3 * i], b = triangles[3 * i + 1];
    int pa = 0;
    while (dt.vertex(t, fv[pa]) != a) ++pa;
    const bool same = dt.vertex(t, fv[(pa + 1) % 3]) == b;
    const FaceId G = dt.tet_adjacent[F];
    const std::uint32_t here = c.tet_cell[t];
    const std::uint32_t there = G == kNone ? c.outside_cell : c.tet_cell[G >> 2];
    c.triangle_cells[i] = same ? std::array<std::uint32_t, 2>{here, there}
                               : std::array<std::uint32_t, 2>{there, here};
  }

  TetId start = kNone;
  for (TetId t = 0; t < slots && start == kNone; ++t)
    if (!dt.is_deleted(t) && !dt.is_ghost(t)) start = t;

  // Volume holes.
  for (std::size_t h = 0; h < plc.num_holes(); ++h) {
    const double* q = plc.holes.data() + 3 * h;
    const std::uint32_t cell =
        start == kNone
            ? kNone
            : cell_of_point(
                  dt, c, q, start, [&](std::uint32_t k) { return k != c.outside_cell; }, nullptr);
    if (cell == kNone || c.cell_kind[cell] == CellKind::Outside) {
      c.warnings.push_back("hole point " + std::to_string(h) + " " + point_text(q) +
                           " lies outside the domain; ignored");
      continue;
    }
    c.cell_kind[cell] = CellKind::Hole;
  }

  // Region seeds, or numbering by the smallest facet index on the boundary.
  c.cell_region.assign(ncells, 0);
  c.cell_attribute.assign(ncells, 0.0);
  c.cell_max_volume.assign(ncells, -1.0);
  if (!plc.regions.empty()) {
    std::vector<std::size_t> seed_of(ncells, SIZE_MAX);
    for (std::size_t r = 0; r < plc.regions.size(); ++r) {
      const PlcRegion& reg = plc.regions[r];
      bool on_surface = false;
      const std::uint32_t cell =
          start == kNone ? kNone
                         : cell_of_point(
                               dt, c, reg.point, start,
                               [&](std::uint32_t k) { return c.cell_kind[k] == CellKind::Region; },
                               &on_surface);
      const std::string name = "region seed " + std::to_string(r) + " (id " +
                               std::to_string(reg.id) + ") " + point_text(reg.point);
      if (cell == kNone || c.cell_kind[cell] == CellKind::Outside) {
        c.warnings.push_back(name + " lies outside the domain; ignored");
        continue;
      }
      if (c.cell_kind[cell] == CellKind::Hole) {
        c.warnings.push_back(name + " lies in a hole; ignored");
        continue;
      }
      if (seed_of[cell] != SIZE_MAX) {
        c.warnings.push_back(name + " lies in the region of seed " + std::to_string(seed_of[cell]) +
                             "; ignored");
        continue;
      }
      if (on_surface)
        c.warnings.push_back(name + " lies on the surface; given to the region on one side");
      seed_of[cell] = r;
      c.cell_region[cell] = reg.id;
      c.cell_attribute[cell] = reg.attribute;
      c.cell_max_volume[cell] = reg.max_volume;
    }
  } else {
    std::vector<std::uint64_t> key(ncells, UINT64_MAX);
    for (std::size_t i = 0; i < ntri; ++i) {
      const std::uint64_t f = triangle_facet.empty() ? i : triangle_facet[i];
      for (int s = 0; s < 2; ++s) {
        const std::uint32_t cell = c.triangle_cells[i][s];
        if (cell == kNone) continue;
        key[cell] = std::min(key[cell], 2 * f + static_cast<std::uint64_t>(s));
      }
    }
    std::vector<std::uint32_t> order;
    for (std::uint32_t k = 0; k < ncells; ++k)
      if (c.cell_kind[k] == CellKind::Region) order.push_back(k);
    std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
      return key[x] != key[y] ? key[x] < key[y] : x < y;
    });
    for (std::size_t n = 0; n < order.size(); ++n) {
      c.cell_region[order[n]] = static_cast<int>(n + 1);
      c.cell_attribute[order[n]] = static_cast<double>(n + 1);
    }
  }
  c.triangle_face = std::move(tri_face);
  return c;
}

}  // namespace delmesh::volume_detail
