/// Mesh writers and readers: round trips through TetGen .node/.ele and VTK .vtu (read back with
/// delmesh's readers and, where installed, with meshio), atomic replacement, malformed files.

#include "delmesh/io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "delmesh/io/error.hpp"
#include "delmesh/io/points.hpp"
#include "io/temp_dir.hpp"

namespace delmesh::io {
namespace {

using delmesh::testing::TempDir;

/// Five points (the last one a duplicate of the first, a vertex of no tet, as the Delaunay
/// kernel leaves them), two real tets sharing face (1,2,3), one ghost and one deleted slot.
TetMesh sample_mesh(bool regions) {
  TetMesh m;
  const double p[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {0, 0, 0}};
  for (const auto& q : p) m.add_vertex(q);
  TetId a = m.new_tet(0, 1, 2, 3);  // positive: det[(1,0,0),(0,1,0),(0,0,1)] = 1
  TetId dead = m.new_tet(0, 1, 2, 4);
  TetId b = m.new_tet(1, 4, 2, 3);  // across face (1,2,3) from a
  TetId g = m.new_tet(0, 2, 1, kGhost);
  m.delete_tet(dead);
  if (regions) {
    m.tet_region.assign(m.num_tet_slots(), 0);
    m.tet_region[a] = 3;
    m.tet_region[b] = -7;
  }
  (void)g;
  return m;
}

/// Real tets as (v0 v1 v2 v3 region) rows, in slot order.
std::vector<std::vector<long>> real_tets(const TetMesh& m) {
  std::vector<std::vector<long>> rows;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    std::vector<long> r;
    for (int i = 0; i < 4; ++i) r.push_back(m.vertex(t, i));
    r.push_back(m.tet_region.empty() ? 0 : m.tet_region[t]);
    rows.push_back(r);
  }
  return rows;
}

void expect_same_mesh(const TetMesh& written, const TetMesh& read) {
  EXPECT_EQ(read.coords, written.coords);
  EXPECT_EQ(real_tets(read), real_tets(written));
  EXPECT_EQ(read.tet_region.empty(), written.tet_region.empty());
  // The reader links the shared face (1,2,3) of the two tets and nothing else.
  std::size_t linked = 0;
  for (FaceId f : read.tet_adjacent) linked += f != kNone;
  EXPECT_EQ(linked, 2u);
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(WriteTetgen, RoundTripAndTetgenLayout) {
  for (bool regions : {false, true}) {
    TempDir dir;
    TetMesh m = sample_mesh(regions);
    write_mesh(m, dir.file("out.ele"));
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"out.node", "out.ele"}));
    std::string ele = slurp(dir.file("out.ele"));
    EXPECT_EQ(ele.substr(0, ele.find('\n')), regions ? "2  4  1" : "2  4  0");
    // 1-based, like TetGen.
    EXPECT_NE(ele.find(regions ? "\n1 1 2 3 4 3\n2 2 5 3 4 -7\n" : "\n1 1 2 3 4\n2 2 5 3 4\n"),
              std::string::npos)
        << ele;
    std::string node = slurp(dir.file("out.node"));
    EXPECT_EQ(node.substr(0, node.find('\n')), "6  3  0  0");
    expect_same_mesh(m, read_mesh(dir.file("out.node")));
    expect_same_mesh(m, read_tetgen(dir.file("out")));
    // The .node file is also a point set.
    EXPECT_EQ(read_points(dir.file("out.node")), m.coords);
  }
}

TEST(WriteTetgen, NodeNameWritesBothAndCoordinatesRoundTripExactly) {
  TempDir dir;
  TetMesh m = sample_mesh(false);
  m.coords[0] = 0.1;
  m.coords[1] = -1.0 / 3.0;
  m.coords[2] = 6.02214076e23;
  write_mesh(m, dir.file("mesh.node"));
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"mesh.node", "mesh.ele"}));
  EXPECT_EQ(read_tetgen(dir.file("mesh.ele")).coords, m.coords);
}

TEST(WriteVtu, RoundTrip) {
  for (bool regions : {false, true}) {
    TempDir dir;
    TetMesh m = sample_mesh(regions);
    write_mesh(m, dir.file("out.vtu"));
    EXPECT_EQ(dir.entries(), (std::set<std::string>{"out.vtu"}));
    std::string text = slurp(dir.file("out.vtu"));
    EXPECT_EQ(text.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"", 0), 0u);
    EXPECT_EQ(text.find("Name=\"region\"") != std::string::npos, regions);
    EXPECT_NE(text.find("NumberOfPoints=\"6\" NumberOfCells=\"2\""), std::string::npos);
    expect_same_mesh(m, read_mesh(dir.file("out.vtu")));
  }
}

TEST(WriteVtu, IndependentParseOfTheAppendedBlock) {
  // Decode the raw appended data by hand, following the VTK XML format description, rather than
  // with delmesh's reader.
  TempDir dir;
  TetMesh m = sample_mesh(true);
  write_vtu(m, dir.file("m.vtu"));
  std::string text = slurp(dir.file("m.vtu"));
  std::size_t start = text.find('_', text.find("<AppendedData encoding=\"raw\">")) + 1;
  auto block = [&](const char* name) {
    std::size_t tag = text.find(std::string("Name=\"") + name + "\"");
    std::size_t off = text.find("offset=\"", tag) + 8;
    std::uint64_t offset = std::stoull(text.substr(off));
    std::uint64_t bytes;
    std::memcpy(&bytes, text.data() + start + offset, 8);
    return text.substr(start + offset + 8, bytes);
  };
  std::string pts = block("Points");
  ASSERT_EQ(pts.size(), m.coords.size() * 8);
  EXPECT_EQ(std::memcmp(pts.data(), m.coords.data(), pts.size()), 0);
  std::string conn = block("connectivity");
  ASSERT_EQ(conn.size(), 8u * 8u);
  std::int64_t c[8];
  std::memcpy(c, conn.data(), sizeof c);
  EXPECT_EQ(std::vector<std::int64_t>(c, c + 8),
            (std::vector<std::int64_t>{0, 1, 2, 3, 1, 4, 2, 3}));
  std::string off = block("offsets");
  std::int64_t o[2];
  ASSERT_EQ(off.size(), sizeof o);
  std::memcpy(o, off.data(), sizeof o);
  EXPECT_EQ(o[0], 4);
  EXPECT_EQ(o[1], 8);
  EXPECT_EQ(block("types"), std::string("\x0a\x0a"));
  std::string reg = block("region");
  std::int32_t r[2];
  ASSERT_EQ(reg.size(), sizeof r);
  std::memcpy(r, reg.data(), sizeof r);
  EXPECT_EQ(r[0], 3);
  EXPECT_EQ(r[1], -7);
  EXPECT_EQ(text.substr(text.size() - 30), "\n  </AppendedData>\n</VTKFile>\n");
}

bool have_meshio() {
  return std::system("/usr/bin/python3 -c 'import meshio' >/dev/null 2>&1") == 0;
}

TEST(WriteVtu, MeshioReadsIt) {
  if (!have_meshio()) GTEST_SKIP() << "/usr/bin/python3 with meshio not available";
  TempDir dir;
  TetMesh m = sample_mesh(true);
  write_vtu(m, dir.file("m.vtu"));
  std::string script = dir.write("check.py",
                                 "import sys, meshio\n"
                                 "m = meshio.read(sys.argv[1])\n"
                                 "assert m.points.shape == (6, 3), m.points.shape\n"
                                 "assert abs(m.points[4][0] - 1) == 0\n"
                                 "t = m.cells_dict['tetra']\n"
                                 "assert t.tolist() == [[0, 1, 2, 3], [1, 4, 2, 3]], t\n"
                                 "r = m.cell_data_dict['region']['tetra']\n"
                                 "assert r.tolist() == [3, -7], r\n"
                                 "print('ok')\n");
  std::string cmd = "/usr/bin/python3 " + script + " " + dir.file("m.vtu") + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  int status = pclose(p);
  EXPECT_EQ(status, 0) << out;
  EXPECT_EQ(out, "ok\n");
}

TEST(AtomicWrite, FailureLeavesExistingFileAndNoTemporary) {
  TempDir dir;
  std::string vtu = dir.write("m.vtu", "old");
  std::string node = dir.write("m.node", "old");
  TetMesh bad = sample_mesh(false);
  bad.tet_vertices[0] = 99;  // out of range: detected while writing
  EXPECT_THROW(write_vtu(bad, vtu), WriteError);
  EXPECT_THROW(write_tetgen(bad, node), WriteError);
  EXPECT_EQ(slurp(vtu), "old");
  EXPECT_EQ(slurp(node), "old");
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"m.vtu", "m.node"}));
}

TEST(AtomicWrite, MissingDirectoryAndUnknownExtension) {
  TempDir dir;
  TetMesh m = sample_mesh(false);
  try {
    write_mesh(m, dir.file("no/such/dir/m.vtu"));
    ADD_FAILURE() << "no exception";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.file("no/such/dir/m.vtu") + ": cannot create: No such file or directory");
  }
  EXPECT_THROW(write_mesh(m, dir.file("m.obj")), WriteError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ReadMesh, Malformed) {
  TempDir dir;
  dir.write("a.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  auto error_of = [&](const std::string& ele) {
    dir.write("a.ele", ele);
    try {
      read_tetgen(dir.file("a.node"));
    } catch (const ReadError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ele = dir.file("a.ele");
  EXPECT_EQ(error_of("1 4 0\n1 1 2 3\n"), ele + ":2: expected 5 numbers (index, 4 nodes), got 4");
  EXPECT_EQ(error_of("1 4 0\n1 1 2 3 5\n"), ele + ":2: expected a point index in 1..4, got '5'");
  EXPECT_EQ(error_of("2 4 0\n1 1 2 3 4\n"), ele + ":2: expected 2 tetrahedra, file ends after 1");
  EXPECT_EQ(error_of("1 4 1\n1 1 2 3 4 0.5\n"),
            ele + ":2: expected an integer region attribute, got '0.5'");
  EXPECT_EQ(error_of("1 3 0\n"), ele + ":1: expected 4 or 10 nodes per tetrahedron, got 3");

  std::string vtu = dir.write("b.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\">\n");
  try {
    read_mesh(vtu);
    ADD_FAILURE() << "no exception";
  } catch (const ReadError& e) {
    EXPECT_EQ(std::string(e.what()), vtu + ":2: expected <VTKFile type=\"UnstructuredGrid\">");
  }
  std::string missing = dir.file("none.vtu");
  EXPECT_THROW(read_mesh(missing), ReadError);
}

TEST(ReadVtu, AsciiArrays) {
  TempDir dir;
  std::string p =
      dir.write("a.vtu",
                "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
                "<UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n"
                "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">\n"
                "0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n"
                "<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 "
                "3</DataArray>\n"
                "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">4</DataArray>\n"
                "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray></Cells>\n"
                "</Piece></UnstructuredGrid></VTKFile>\n");
  TetMesh m = read_vtu(p);
  EXPECT_EQ(m.coords, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(m.tet_vertices, (std::vector<VertexId>{0, 1, 2, 3}));
}

}  // namespace
}  // namespace delmesh::io
