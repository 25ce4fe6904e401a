#include "io/mesh_build.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace delmesh::io::detail {

void finish_read_mesh(TetMesh& mesh) {
  const std::size_t nt = mesh.tet_vertices.size() / 4;
  mesh.tet_flags.assign(nt, 0);
  mesh.free_tets.clear();
  mesh.vertex_tet.assign(mesh.num_vertices(), kNone);
  mesh.tet_adjacent.assign(4 * nt, kNone);
  for (TetId t = 0; t < nt; ++t) {
    for (int i = 0; i < 4; ++i) mesh.vertex_tet[mesh.vertex(t, i)] = t;
  }
  // Each face as its sorted vertex triple plus its handle 4t+f; equal triples are neighbours.
  struct Face {
    std::array<VertexId, 3> v;
    FaceId handle;
  };
  std::vector<Face> faces;
  faces.reserve(4 * nt);
  for (TetId t = 0; t < nt; ++t) {
    for (int f = 0; f < 4; ++f) {
      Face face;
      for (int k = 0; k < 3; ++k) face.v[k] = mesh.vertex(t, kFaceVertex[f][k]);
      std::sort(face.v.begin(), face.v.end());
      face.handle = 4 * t + static_cast<FaceId>(f);
      faces.push_back(face);
    }
  }
  std::sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
    return a.v != b.v ? a.v < b.v : a.handle < b.handle;
  });
  for (std::size_t i = 0; i + 1 < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].v == faces[i].v) ++j;
    // Only a face shared by exactly two tets is an interior face; more is a non-manifold input
    // that is left unlinked rather than linked arbitrarily.
    if (j - i == 2) {
      mesh.tet_adjacent[faces[i].handle] = faces[i + 1].handle;
      mesh.tet_adjacent[faces[i + 1].handle] = faces[i].handle;
    }
    i = j;
  }
}

void match_boundary_faces(const TetMesh& mesh, BoundaryFaces& faces) {
  using Key = std::array<VertexId, 3>;
  std::vector<std::pair<Key, FaceId>> tet_faces;
  tet_faces.reserve(4 * mesh.num_tet_slots());
  for (TetId t = 0; t < mesh.num_tet_slots(); ++t) {
    for (int f = 0; f < 4; ++f) {
      Key k;
      for (int i = 0; i < 3; ++i) k[i] = mesh.vertex(t, kFaceVertex[f][i]);
      std::sort(k.begin(), k.end());
      tet_faces.emplace_back(k, 4 * t + static_cast<FaceId>(f));
    }
  }
  std::sort(tet_faces.begin(), tet_faces.end());
  faces.face.assign(faces.size(), kNone);
  for (std::size_t i = 0; i < faces.size(); ++i) {
    Key k{faces.tri[3 * i], faces.tri[3 * i + 1], faces.tri[3 * i + 2]};
    std::sort(k.begin(), k.end());
    auto it = std::lower_bound(tet_faces.begin(), tet_faces.end(), std::make_pair(k, FaceId(0)));
    if (it != tet_faces.end() && it->first == k) faces.face[i] = it->second;
  }
}

}  // namespace delmesh::io::detail
