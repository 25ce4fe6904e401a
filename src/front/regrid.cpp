#include "delmesh/front/regrid.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

#include "delmesh/geom/predicates.hpp"
#include "delmesh/mesh/traversal.hpp"
#include "geom/point_text.hpp"

namespace delmesh {
namespace {

bool marked(const TetMesh& m, TetId t) {
  return (m.tet_flags[t] & kTetMarked) != 0;
}

/// True iff every tet around the edge (x,y) of tet t is marked, walking across the faces
/// that contain the edge.
bool edge_ring_marked(const TetMesh& m, TetId t, VertexId x, VertexId y) {
  const TetId start = t;
  // Enter through nothing; leave through one of the two faces containing x and y.
  int leave = -1;
  for (int f = 0; f < 4; ++f)
    if (m.vertex(t, f) != x && m.vertex(t, f) != y) {
      leave = f;
      break;
    }
  for (std::size_t guard = 0; guard < m.num_tet_slots() + 1; ++guard) {
    if (!marked(m, t)) return false;
    const FaceId A = m.adjacent(t, leave);
    if (A == kNone) return false;
    const TetId n = A >> 2;
    const int entered = static_cast<int>(A & 3);
    if (n == start) return true;
    // In n, the other face containing x and y: opposite the vertex that is neither x, y, nor
    // the vertex opposite the entered face.
    int next = -1;
    for (int f = 0; f < 4; ++f) {
      const VertexId w = m.vertex(n, f);
      if (f != entered && w != x && w != y) next = f;
    }
    if (next < 0) return false;
    t = n;
    leave = next;
  }
  return false;
}

struct SavedTet {
  TetId slot;
  std::array<VertexId, 4> v;
  std::array<FaceId, 4> adj;
  std::uint8_t flags;
  std::int32_t region;
};

}  // namespace

RegridResult regrid(TetMesh& m, std::span<const TetId> cavity, std::span<const double> insert_xyz,
                    std::span<const VertexId> remove, const FrontOptions& options) {
  if (insert_xyz.size() % 3 != 0)
    throw RegridError("regrid: insert_xyz must hold 3 coordinates per point");
  std::vector<TetId> cav(cavity.begin(), cavity.end());
  auto unmark_all = [&] {
    for (const TetId t : cav)
      if (t < m.num_tet_slots()) m.tet_flags[t] &= static_cast<std::uint8_t>(~kTetMarked);
  };
  auto fail = [&](const std::string& why) {
    unmark_all();
    throw RegridError("regrid: " + why);
  };
  if (cav.empty()) throw RegridError("regrid: the cavity is empty");
  for (std::size_t i = 0; i < cav.size(); ++i) {
    const TetId t = cav[i];
    if (t >= m.num_tet_slots() || m.is_deleted(t) || m.is_ghost(t) || marked(m, t)) {
      cav.resize(i);  // unmark only what this loop marked
      const std::string why = t >= m.num_tet_slots() ? "is out of range"
                              : m.is_deleted(t)      ? "is deleted"
                              : m.is_ghost(t)        ? "is a ghost tet"
                                                     : "is listed twice or already marked";
      fail("cavity tet " + std::to_string(t) + " " + why);
    }
    m.tet_flags[t] |= kTetMarked;
  }

  // The front: faces of the surrounding tets, pointing into the cavity.
  std::vector<FaceId> front;
  std::vector<VertexId> cav_verts, bnd_verts;
  for (const TetId t : cav) {
    for (int f = 0; f < 4; ++f) {
      cav_verts.push_back(m.vertex(t, f));
      const FaceId A = m.adjacent(t, f);
      if (A == kNone) fail("cavity tet " + std::to_string(t) + " has an open face");
      if (marked(m, A >> 2)) continue;
      front.push_back(A);
      for (const int k : kFaceVertex[f]) bnd_verts.push_back(m.vertex(t, k));
    }
  }
  auto sort_unique = [](std::vector<VertexId>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  sort_unique(cav_verts);
  sort_unique(bnd_verts);

  std::vector<VertexId> rem(remove.begin(), remove.end());
  std::sort(rem.begin(), rem.end());
  if (std::adjacent_find(rem.begin(), rem.end()) != rem.end())
    fail("vertex " + std::to_string(*std::adjacent_find(rem.begin(), rem.end())) +
         " is listed twice for removal");
  for (const VertexId v : rem) {
    if (!std::binary_search(cav_verts.begin(), cav_verts.end(), v))
      fail("vertex " + std::to_string(v) + " to remove is not a vertex of the cavity");
    if (std::binary_search(bnd_verts.begin(), bnd_verts.end(), v))
      fail("vertex " + std::to_string(v) + " to remove lies on the cavity's boundary");
  }

  // Each inserted point must lie strictly inside the cavity: in the relative interior of a
  // cell of the cavity's triangulation that is not on its boundary.
  const std::size_t num_new = insert_xyz.size() / 3;
  for (std::size_t i = 0; i < num_new; ++i) {
    const double* p = insert_xyz.data() + 3 * i;
    bool found = false;
    for (const TetId t : cav) {
      int zero[4], nz = 0;
      bool inside = true;
      for (int f = 0; f < 4 && inside; ++f) {
        const auto& fv = kFaceVertex[f];
        const Sign s = geom::orient3d(m.point(m.vertex(t, fv[0])), m.point(m.vertex(t, fv[1])),
                                      m.point(m.vertex(t, fv[2])), p);
        if (s == Sign::Positive) inside = false;  // beyond face f
        if (s == Sign::Zero) zero[nz++] = f;
      }
      if (!inside) continue;
      found = true;
      if (nz == 3) fail("point " + geom::point_text(p) + " coincides with a vertex");
      if (nz == 1) {
        const FaceId A = m.adjacent(t, zero[0]);
        if (!marked(m, A >> 2))
          fail("point " + geom::point_text(p) + " lies on the cavity's boundary");
      }
      if (nz == 2) {
        VertexId e[2];
        int ne = 0;
        for (int k = 0; k < 4; ++k)
          if (k != zero[0] && k != zero[1]) e[ne++] = m.vertex(t, k);
        if (!edge_ring_marked(m, t, e[0], e[1]))
          fail("point " + geom::point_text(p) + " lies on an edge of the cavity's boundary");
      }
      break;
    }
    if (!found) fail("point " + geom::point_text(p) + " is not inside the cavity");
  }
  {
    std::vector<std::array<double, 3>> pts(num_new);
    for (std::size_t i = 0; i < num_new; ++i)
      pts[i] = {insert_xyz[3 * i], insert_xyz[3 * i + 1], insert_xyz[3 * i + 2]};
    std::sort(pts.begin(), pts.end());
    if (std::adjacent_find(pts.begin(), pts.end()) != pts.end())
      fail("two inserted points coincide");
  }

  // Save for rollback, then cut the cavity out.
  std::vector<SavedTet> saved;
  saved.reserve(cav.size());
  std::int32_t region = 0;
  bool one_region = !m.tet_region.empty();
  for (const TetId t : cav) {
    SavedTet s;
    s.slot = t;
    for (int i = 0; i < 4; ++i) {
      s.v[i] = m.vertex(t, i);
      s.adj[i] = m.adjacent(t, i);
    }
    s.flags = static_cast<std::uint8_t>(m.tet_flags[t] & ~kTetMarked);
    s.region = m.tet_region.empty() ? 0 : m.tet_region[t];
    if (one_region && s.region != m.tet_region[cav[0]]) one_region = false;
    saved.push_back(s);
  }
  if (one_region) region = m.tet_region[cav[0]];
  std::vector<TetId> saved_hints(cav_verts.size());
  for (std::size_t i = 0; i < cav_verts.size(); ++i) saved_hints[i] = m.vertex_tet[cav_verts[i]];
  const std::size_t old_nv = m.num_vertices();
  const std::size_t old_slots = m.num_tet_slots();

  unmark_all();
  for (const FaceId A : front) m.tet_adjacent[A] = kNone;
  std::vector<TetId> order = cav;
  std::sort(order.begin(), order.end(), std::greater<>());
  for (const TetId t : order) m.delete_tet(t);  // smallest slot reused first
  for (const VertexId v : cav_verts) m.vertex_tet[v] = kNone;

  RegridResult result;
  std::vector<VertexId> cand;
  cand.reserve(cav_verts.size() + num_new);
  for (const VertexId v : cav_verts)
    if (!std::binary_search(rem.begin(), rem.end(), v)) cand.push_back(v);
  for (std::size_t i = 0; i < num_new; ++i) {
    const VertexId v = m.add_vertex(insert_xyz.data() + 3 * i);
    result.inserted.push_back(v);
    cand.push_back(v);
  }

  auto rollback = [&] {
    for (const TetId t : result.tets) m.delete_tet(t);
    std::vector<TetId> slots = cav;
    std::sort(slots.begin(), slots.end());
    // Slots the fill appended go away again; the cavity's slots are taken back.
    std::erase_if(m.free_tets, [&](TetId t) {
      return t >= old_slots || std::binary_search(slots.begin(), slots.end(), t);
    });
    m.tet_vertices.resize(4 * old_slots);
    m.tet_adjacent.resize(4 * old_slots);
    m.tet_flags.resize(old_slots);
    if (!m.tet_region.empty()) m.tet_region.resize(old_slots);
    for (const SavedTet& s : saved) {
      for (int i = 0; i < 4; ++i) {
        m.tet_vertices[4 * std::size_t(s.slot) + i] = s.v[i];
        m.tet_adjacent[4 * std::size_t(s.slot) + i] = s.adj[i];
      }
      m.tet_flags[s.slot] = s.flags;
      if (!m.tet_region.empty()) m.tet_region[s.slot] = s.region;
    }
    for (const SavedTet& s : saved)
      for (int i = 0; i < 4; ++i)
        if (!std::binary_search(slots.begin(), slots.end(), s.adj[i] >> 2))
          m.tet_adjacent[s.adj[i]] = 4 * s.slot + static_cast<FaceId>(i);
    for (std::size_t i = 0; i < cav_verts.size(); ++i) m.vertex_tet[cav_verts[i]] = saved_hints[i];
    m.coords.resize(3 * old_nv);
    m.vertex_tet.resize(old_nv);
  };

  try {
    result.stats = advance_front(m, front, cand, options, &result.tets);
  } catch (...) {
    rollback();
    throw;
  }
  for (const VertexId v : cand)
    if (m.vertex_tet[v] == kNone) {
      rollback();
      throw RegridError("regrid: vertex " + std::to_string(v) +
                        " is not a vertex of the refilled cavity (is the cavity's boundary "
                        "Delaunay for the new point set?)");
    }
  if (one_region)
    for (const TetId t : result.tets) m.tet_region[t] = region;
  return result;
}

}  // namespace delmesh
