#pragma once
/// \file
/// Small hand-built MeshResults for the tests of the topological operations: points and tets
/// in, adjacency, face markers (every face without a neighbour gets marker 1), vertex hints
/// and region summaries out. Tets given with negative orientation are turned around.
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <vector>

#include "delmesh/geom/measures.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/volume/mesh.hpp"
#include "improve/improve_detail.hpp"

namespace delmesh::test {

inline std::array<VertexId, 3> face_key(const TetMesh& m, TetId t, int f) {
  std::array<VertexId, 3> k;
  for (int i = 0; i < 3; ++i) k[i] = m.vertex(t, kFaceVertex[f][i]);
  std::sort(k.begin(), k.end());
  return k;
}

/// A context over `r` with no vertex freedoms (what the topological operations need).
inline improve_detail::Context context_of(MeshResult& r) {
  improve_detail::Context c;
  c.result = &r;
  return c;
}

inline MeshResult hand_mesh(const std::vector<std::array<double, 3>>& points,
                            const std::vector<std::array<VertexId, 4>>& tets,
                            const std::vector<std::int32_t>& regions = {}) {
  MeshResult r;
  TetMesh& m = r.mesh;
  for (const auto& p : points) m.add_vertex(p.data());
  m.tet_region.resize(0);
  for (std::size_t i = 0; i < tets.size(); ++i) {
    auto q = tets[i];
    const Sign s = geom::orient3d(m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3]));
    if (s == Sign::Zero) throw std::logic_error("hand_mesh: flat tet");
    if (s == Sign::Negative) std::swap(q[0], q[1]);
    m.new_tet(q[0], q[1], q[2], q[3]);
  }
  m.tet_region.assign(m.num_tet_slots(), 1);
  for (std::size_t i = 0; i < regions.size() && i < tets.size(); ++i) m.tet_region[i] = regions[i];
  std::map<std::array<VertexId, 3>, FaceId> open;
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    for (int f = 0; f < 4; ++f) {
      const auto k = face_key(m, t, f);
      const auto it = open.find(k);
      if (it == open.end()) {
        open.emplace(k, 4 * t + f);
      } else {
        m.link(t, f, it->second >> 2, static_cast<int>(it->second & 3));
        open.erase(it);
      }
    }
  r.face_marker.assign(4 * m.num_tet_slots(), kNoFaceMarker);
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    for (int f = 0; f < 4; ++f) {
      const FaceId adj = m.adjacent(t, f);
      if (adj == kNone || m.tet_region[t] != m.tet_region[adj >> 2])
        r.face_marker[4 * std::size_t(t) + f] = 1;
    }
    for (int i = 0; i < 4; ++i) m.vertex_tet[m.vertex(t, i)] = t;
  }
  std::map<std::int32_t, RegionSummary> by_id;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    RegionSummary& g = by_id[m.tet_region[t]];
    g.id = g.attribute = m.tet_region[t];
    ++g.tets;
    g.volume += geom::tet_signed_volume(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                        m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
  }
  for (const auto& [id, g] : by_id) r.regions.push_back(g);
  r.stats.vertices = m.num_vertices();
  r.stats.tets = m.num_live_tets();
  return r;
}

/// Mark the interior face shared by the tets holding `tri` (both sides) with `marker`.
inline void mark_face(MeshResult& r, std::array<VertexId, 3> tri, int marker) {
  std::sort(tri.begin(), tri.end());
  for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t)
    for (int f = 0; f < 4; ++f)
      if (!r.mesh.is_deleted(t) && face_key(r.mesh, t, f) == tri)
        r.face_marker[4 * std::size_t(t) + f] = marker;
}

/// Sum of the live tets' volumes.
inline double total_volume(const TetMesh& m) {
  double v = 0;
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    if (!m.is_deleted(t))
      v += geom::tet_signed_volume(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                   m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3)));
  return v;
}

/// Smallest dihedral angle over the live tets.
inline double worst_angle(const TetMesh& m) {
  double w = 180;
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    if (!m.is_deleted(t))
      w = std::min(w, geom::tet_min_dihedral(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)),
                                             m.point(m.vertex(t, 2)), m.point(m.vertex(t, 3))));
  return w;
}

/// The boundary faces (sorted vertex triples) with their markers, of the live tets.
inline std::map<std::array<VertexId, 3>, int> boundary_faces(const MeshResult& r) {
  std::map<std::array<VertexId, 3>, int> out;
  for (TetId t = 0; t < r.mesh.num_tet_slots(); ++t)
    if (!r.mesh.is_deleted(t))
      for (int f = 0; f < 4; ++f)
        if (r.mesh.adjacent(t, f) == kNone)
          out[face_key(r.mesh, t, f)] = r.face_marker[4 * std::size_t(t) + f];
  return out;
}

}  // namespace delmesh::test
