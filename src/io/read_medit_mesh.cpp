/// Medit .mesh as a tetrahedral mesh (format: see read_medit.cpp, which reads the same files as
/// boundary descriptions): Vertices, Tetrahedra (ref → region) and Triangles (ref → boundary
/// marker); the other sections are skipped.

#include <string>
#include <vector>

#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "io/medit_tokens.hpp"
#include "io/mesh_build.hpp"

namespace delmesh::io {

TetMesh read_medit_mesh(const std::string& path, BoundaryFaces* faces) {
  const std::string text = detail::load_file(path);
  detail::TokenStream in(path, text);
  TetMesh mesh;
  BoundaryFaces boundary;
  int dim = 0;
  bool have_vertices = false, have_tets = false;
  std::string_view token;
  while (in.next(token)) {
    const std::string key = detail::lower(token);
    if (key == "end") break;
    if (key == "meshversionformatted") {
      in.count("the mesh version");
    } else if (key == "dimension") {
      const std::uint64_t d = in.count("the dimension");
      if (d != 3) in.fail("expected Dimension 3, got " + std::to_string(d));
      dim = 3;
    } else if (key == "vertices") {
      if (dim != 3) in.fail("`Vertices` before `Dimension 3`");
      if (have_vertices) in.fail("a second `Vertices` section");
      have_vertices = true;
      const std::uint64_t n = in.count("the vertex count");
      if (n >= kNone) in.fail("too many vertices");
      mesh.coords.reserve(3 * in.reserve_hint(n));
      for (std::uint64_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) mesh.coords.push_back(in.coordinate());
        in.marker("a vertex reference");
      }
    } else if (key == "triangles" || key == "tetrahedra") {
      if (!have_vertices) in.fail("`" + std::string(token) + "` before `Vertices`");
      const bool tets = key == "tetrahedra";
      have_tets = have_tets || tets;
      const std::uint64_t n = in.count("the " + key + " count");
      const std::size_t nv = mesh.num_vertices();
      for (std::uint64_t i = 0; i < n; ++i) {
        if (tets) {
          for (int k = 0; k < 4; ++k) mesh.tet_vertices.push_back(in.vertex(nv));
          mesh.tet_region.push_back(in.marker("a tetrahedron reference"));
        } else {
          for (int k = 0; k < 3; ++k) boundary.tri.push_back(in.vertex(nv));
          boundary.marker.push_back(in.marker("a triangle reference"));
        }
      }
    } else {
      const int size = detail::skipped_record_size(key, dim == 0 ? 3 : dim, true);
      if (size == 0) in.fail("unknown or unsupported Medit keyword " + detail::quote(token));
      const std::uint64_t n = in.count("the " + key + " count");
      in.skip_reals(n * static_cast<std::uint64_t>(size));
    }
  }
  if (dim != 3) in.fail("no `Dimension 3` found");
  if (!have_tets || mesh.tet_vertices.empty())
    in.fail("no `Tetrahedra`: this is a surface (mesh it with `delmesh mesh`)");
  detail::finish_read_mesh(mesh);
  if (faces) {
    *faces = std::move(boundary);
    detail::match_boundary_faces(mesh, *faces);
  }
  return mesh;
}

}  // namespace delmesh::io
