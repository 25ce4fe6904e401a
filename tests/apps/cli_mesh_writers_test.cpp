/// `delmesh delaunay POINTS -o OUT` with the Gmsh, Medit and TetGen .face outputs, and `delmesh
/// convert` to them.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include "apps/cli_run.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "io/temp_dir.hpp"

namespace {

using delmesh::testing::TempDir;

using delmesh::testing::slurp;

/// Runs delmesh with `args` (no quoting needed: temporary paths), output to `dir`/log.
int run_delmesh(const TempDir& dir, const std::string& args) {
  const std::string cmd =
      std::string(DELMESH_BINARY) + " " + args + " >" + dir.file("log") + " 2>&1";
  return std::system(cmd.c_str());
}

std::string random_xyz(std::size_t n) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < n; ++i) out << u(rng) << ' ' << u(rng) << ' ' << u(rng) << '\n';
  return out.str();
}

/// The value after `header` in a section header line: `$Elements\nB N min max`.
std::size_t msh_count(const std::string& text, const std::string& section, int field) {
  std::istringstream in(text.substr(text.find(section) + section.size()));
  std::size_t v = 0;
  for (int i = 0; i <= field; ++i) in >> v;
  return v;
}

TEST(CliMeshWriters, DelaunayToMshMeshAndFace) {
  TempDir dir;
  const std::string pts = dir.write("pts.xyz", random_xyz(500));
  ASSERT_EQ(run_delmesh(dir, "delaunay " + pts + " -o " + dir.file("out.msh")), 0)
      << slurp(dir.file("log"));
  const std::string msh = slurp(dir.file("out.msh"));
  ASSERT_EQ(msh.rfind("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", 0), 0u) << msh.substr(0, 100);
  EXPECT_EQ(msh_count(msh, "$Nodes\n", 1), 500u);
  EXPECT_NE(msh.find("$EndElements\n"), std::string::npos);
  EXPECT_NE(slurp(dir.file("log")).find("out.msh"), std::string::npos);

  ASSERT_EQ(run_delmesh(dir, "delaunay " + pts + " -o " + dir.file("out.face")), 0)
      << slurp(dir.file("log"));
  ASSERT_EQ(run_delmesh(dir, "convert " + dir.file("out.ele") + " " + dir.file("conv.mesh")), 0)
      << slurp(dir.file("log"));
  const std::string mesh = slurp(dir.file("conv.mesh"));
  EXPECT_EQ(mesh.rfind("MeshVersionFormatted 2", 0), 0u);
  // The boundary found from the file (no adjacency) equals the one of the Delaunay mesh.
  std::istringstream face(slurp(dir.file("out.face")));
  std::size_t faces = 0;
  face >> faces;
  std::istringstream tri(mesh.substr(mesh.find("Triangles\n") + 10));
  std::size_t triangles = 0;
  tri >> triangles;
  EXPECT_EQ(triangles, faces);
  EXPECT_EQ(msh_count(msh, "$Elements\n", 1),
            faces + delmesh::io::read_mesh(dir.file("out.ele")).num_real_tets());
  const std::set<std::string> names = dir.entries();
  for (const char* n : {"out.msh", "out.node", "out.ele", "out.face", "conv.mesh"}) {
    EXPECT_EQ(names.count(n), 1u) << n;
  }
}

}  // namespace
