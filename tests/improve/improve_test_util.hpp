#pragma once
/// \file
/// Shared helpers of the improve layer's tests: small hand-built MeshResults (hand_mesh for
/// the topological operations: adjacency, face markers on every face without a neighbour,
/// regions; make_result and the octahedron star for the vertex moves, whose optimum is
/// known), measures of a mesh (volume, worst angle, bad tets, boundary faces) and a refined
/// mesh of a shared-data input.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "delmesh/geom/measures.hpp"
#include "delmesh/geom/predicates.hpp"
#include "delmesh/io/read_plc.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/refine/refine.hpp"
#include "delmesh/volume/check_mesh.hpp"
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

/// The MeshResult of `points` and `tets` (a tet given with negative orientation is turned
/// around; a flat one throws), linked by shared faces, each face without a neighbour or between
/// two regions marked 1, regions `regions` (default 1) with their summaries.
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

// --- stars of one vertex, measures, refined inputs ---------------------------------------

/// A MeshResult holding the given tets (each reoriented to be positive), linked by their
/// shared faces, one region, no face markers.
inline MeshResult make_result(const std::vector<double>& points,
                              const std::vector<std::array<VertexId, 4>>& tets) {
  MeshResult r;
  TetMesh& m = r.mesh;
  for (std::size_t i = 0; i < points.size(); i += 3) m.add_vertex(&points[i]);
  std::map<std::array<VertexId, 3>, FaceId> open;
  for (std::array<VertexId, 4> q : tets) {
    if (geom::orient3d(m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3])) ==
        Sign::Negative)
      std::swap(q[0], q[1]);
    const TetId t = m.new_tet(q[0], q[1], q[2], q[3]);
    for (int f = 0; f < 4; ++f) {
      std::array<VertexId, 3> key{};
      for (int k = 0; k < 3; ++k) key[k] = q[kFaceVertex[f][k]];
      std::sort(key.begin(), key.end());
      const auto it = open.find(key);
      if (it == open.end()) {
        open[key] = 4 * t + static_cast<FaceId>(f);
      } else {
        m.link(t, f, it->second >> 2, static_cast<int>(it->second & 3));
        open.erase(it);
      }
    }
  }
  m.vertex_tet.assign(m.num_vertices(), kNone);
  for (TetId t = 0; t < m.num_tet_slots(); ++t)
    for (int i = 0; i < 4; ++i) m.vertex_tet[m.vertex(t, i)] = t;
  m.tet_region.assign(m.num_tet_slots(), 1);
  r.face_marker.assign(4 * m.num_tet_slots(), kNoFaceMarker);
  return r;
}

/// Offset of the hand-made stars, so that no coordinate is a trivial 0.
inline constexpr double kStarOffset[3] = {0.1, 0.25, 0.7};

/// The octahedron with vertices offset ± e_k (ids 0..5: +x, -x, +y, -y, +z, -z) and a centre
/// vertex 6 at offset + shift, split into the 8 tets around the centre (only the 4 with z >= 0
/// when `upper_half`). The centre's best position is the offset: there the worst dihedral angle
/// is acos(1/sqrt(3)) = 54.7356 degrees (at the square's edges), and any move lowers it.
/// The outer vertices are input vertices (Fixed); the centre is Free unless the caller adds
/// surface triangles or segments.
inline MeshResult octahedron_star(const double shift[3], bool upper_half = false) {
  std::vector<double> p;
  for (int k = 0; k < 3; ++k)
    for (double s : {1.0, -1.0}) {
      double q[3] = {kStarOffset[0], kStarOffset[1], kStarOffset[2]};
      q[k] += s;
      p.insert(p.end(), q, q + 3);
    }
  for (int k = 0; k < 3; ++k) p.push_back(kStarOffset[k] + shift[k]);
  std::vector<std::array<VertexId, 4>> tets;
  for (VertexId sx = 0; sx < 2; ++sx)
    for (VertexId sy = 0; sy < 2; ++sy)
      for (VertexId sz = 0; sz < (upper_half ? 1u : 2u); ++sz)
        tets.push_back({6, sx, 2 + sy, 4 + sz});
  MeshResult r = make_result(p, tets);
  r.input_vertex = {0, 1, 2, 3, 4, 5};
  return r;
}

inline constexpr double kOctahedronBest = 54.735610317245346;  // acos(1/sqrt(3)), degrees

/// Smallest dihedral angle over the live tets of `mesh` (0 when one is not positive).
inline double worst_angle(const TetMesh& mesh) {
  double w = 180;
  for (TetId t = 0; t < mesh.num_tet_slots(); ++t)
    if (!mesh.is_deleted(t)) w = std::min(w, improve_detail::min_dihedral(mesh, t));
  return w;
}

/// Tets of `mesh` whose smallest dihedral angle is below `degrees`.
inline std::size_t count_below(const TetMesh& mesh, double degrees) {
  std::size_t n = 0;
  for (TetId t = 0; t < mesh.num_tet_slots(); ++t)
    if (!mesh.is_deleted(t) && improve_detail::min_dihedral(mesh, t) < degrees) ++n;
  return n;
}

/// The vertices of the tets below `degrees`, each once, in increasing id.
inline std::vector<VertexId> vertices_of_bad_tets(const TetMesh& mesh, double degrees) {
  std::vector<VertexId> out;
  for (TetId t = 0; t < mesh.num_tet_slots(); ++t)
    if (!mesh.is_deleted(t) && improve_detail::min_dihedral(mesh, t) < degrees)
      for (int i = 0; i < 4; ++i) out.push_back(mesh.vertex(t, i));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

inline std::string shared_data(const std::string& rel) {
  return std::string(DELMESH_SHARED_DATA) + "/" + rel;
}

/// The conformity checker's report (without the Delaunay check) plus the Geometry level of the
/// validity checker: empty when the mesh is valid and conforms.
inline std::string conformity_problems(const MeshResult& r, const Plc& plc) {
  ConformityCheckOptions co;
  co.check_delaunay = false;
  std::string out = check_mesh_conformity(r, plc, co).message();
  const CheckResult g = check(r.mesh, CheckLevel::Geometry);
  if (!g.ok()) out += g.message();
  return out;
}

/// mesh() + refine(q) of a shared-data input; false when the file is absent. `problems`
/// receives conformity_problems of the refined mesh. It should be empty; when it is not (a
/// refine bug, printed so that it is reported), the vertex-move tests still require that the
/// moves add no problem of their own (expect_no_new_problems).
inline bool refined_input(const std::string& rel, double q, Plc& plc, MeshResult& out,
                          std::string& problems) {
  const std::string path = shared_data(rel);
  if (!std::filesystem::exists(path)) return false;
  plc = io::read_plc(path);
  out = mesh(plc);
  RefineOptions ro;
  ro.radius_edge_bound = q;
  ro.region_max_volume = false;
  refine(out, ro);
  problems = conformity_problems(out, plc);
  if (!problems.empty())
    std::printf("%s: the refined mesh already fails the checker:\n%s", rel.c_str(),
                problems.c_str());
  return true;
}

/// After vertex moves: the checker reports exactly what it reported on the refined mesh
/// (nothing, normally).
inline void expect_no_new_problems(const MeshResult& r, const Plc& plc, const std::string& before,
                                   const std::string& what) {
  const std::string after = conformity_problems(r, plc);
  EXPECT_EQ(after, before) << what;
}

}  // namespace delmesh::test
