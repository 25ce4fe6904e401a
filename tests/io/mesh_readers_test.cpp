// The Gmsh .msh (4.1, 2.2) and Medit .mesh tetrahedral mesh readers (include/delmesh/io/
// mesh_io.hpp): files written here by hand in each dialect, regions and markers from physical
// groups and refs, and a file:line message for each malformed file.

#include <gtest/gtest.h>

#include <string>

#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "io/temp_dir.hpp"

namespace {

using delmesh::TetMesh;
using delmesh::io::BoundaryFaces;
using delmesh::testing::TempDir;

std::string read_error(const std::string& path) {
  try {
    (void)delmesh::io::read_mesh(path);
  } catch (const delmesh::io::ReadError& e) {
    return e.what();
  }
  return "";
}

// Two tets (1 2 3 4) and (2 3 4 5) on five nodes; node tags deliberately not 1..5 in 2.2.
const char* kMsh22 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$PhysicalNames\n2\n3 7 \"steel part\"\n2 4 \"boundary_12\"\n$EndPhysicalNames\n"
    "$Nodes\n5\n10 0 0 0\n20 1 0 0\n30 0 1 0\n40 0 0 1\n50 1 1 1\n$EndNodes\n"
    "$Elements\n5\n"
    "1 15 2 0 1 10\n"          // a point element: skipped
    "2 1 2 0 1 10 20\n"        // a line: skipped
    "3 2 2 4 1 10 30 20\n"     // a triangle of physical 4 = boundary_12
    "4 4 2 7 1 10 20 30 40\n"  // tet of physical 7 (not region_N: the tag itself)
    "5 4 2 0 9 20 30 40 50\n"  // no physical: the entity tag 9
    "$EndElements\n"
    "$NodeData\n1\n\"t\"\n$EndNodeData\n";

const char* kMsh41 =
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
    "$PhysicalNames\n2\n3 1 \"region_10\"\n3 2 \"region_20\"\n$EndPhysicalNames\n"
    "$Entities\n0 0 1 2\n"
    "1 0 0 0 1 1 1 0 0\n"       // surface 1, no physical group
    "1 0 0 0 1 1 1 1 1 0\n"     // volume 1 -> physical 1 -> region_10
    "2 0 0 0 1 1 1 1 2 1 -1\n"  // volume 2 -> physical 2 -> region_20
    "$EndEntities\n"
    "$Nodes\n2 5 1 5\n3 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n3 2 0 2\n4\n5\n0 0 1\n1 1 1\n"
    "$EndNodes\n"
    "$Elements\n3 3 1 3\n2 1 2 1\n1 1 3 2\n3 1 4 1\n2 1 2 3 4\n3 2 4 1\n3 2 3 4 5\n$EndElements\n";

}  // namespace

TEST(ReadMsh, Version22WithPhysicalAndEntityTags) {
  TempDir dir;
  BoundaryFaces faces;
  TetMesh m = delmesh::io::read_mesh(dir.write("a.msh", kMsh22), &faces);
  ASSERT_EQ(m.num_vertices(), 5u);
  ASSERT_EQ(m.num_tet_slots(), 2u);
  EXPECT_EQ(m.vertex(1, 3), 4u);  // node tag 50 is the fifth node
  ASSERT_EQ(m.tet_region.size(), 2u);
  EXPECT_EQ(m.tet_region[0], 7);
  EXPECT_EQ(m.tet_region[1], 9);
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_EQ(faces.marker[0], 12);
  EXPECT_EQ(faces.face[0] / 4, 0u);  // a face of the first tet
  // The two tets share a face: adjacency is matched.
  int linked = 0;
  for (delmesh::FaceId h : m.tet_adjacent) linked += h != delmesh::kNone;
  EXPECT_EQ(linked, 2);
}

TEST(ReadMsh, Version41EntitiesAndNamedRegions) {
  TempDir dir;
  BoundaryFaces faces;
  TetMesh m = delmesh::io::read_mesh(dir.write("b.msh", kMsh41), &faces);
  ASSERT_EQ(m.num_tet_slots(), 2u);
  EXPECT_EQ(m.tet_region[0], 10);
  EXPECT_EQ(m.tet_region[1], 20);
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_EQ(faces.marker[0], 1);  // surface entity 1 without a group: its entity tag
}

TEST(ReadMsh, ParametricNodesAndSecondOrderElements) {
  // Nodes on a surface entity with parametric coordinates (u v), a 10-node tet and a 6-node
  // triangle: the corners are kept.
  TempDir dir;
  const std::string path =
      dir.write("p.msh",
                "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                "$Nodes\n2 5 1 5\n3 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n2 1 1 2\n4\n5\n"
                "0 0 1 0.5 0.5\n1 1 1 0.25 0.75\n$EndNodes\n"
                "$Elements\n2 2 1 2\n2 1 9 1\n1 1 2 3 1 2 3\n3 1 11 1\n2 1 2 3 4 1 2 3 4 5 1\n"
                "$EndElements\n");
  BoundaryFaces faces;
  TetMesh m = delmesh::io::read_mesh(path, &faces);
  ASSERT_EQ(m.num_vertices(), 5u);
  EXPECT_EQ(m.point(4)[2], 1.0);
  ASSERT_EQ(m.num_tet_slots(), 1u);
  EXPECT_EQ(m.vertex(0, 3), 3u);
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_EQ(faces.tri[2], 2u);
}

TEST(ReadMsh, MalformedFilesNameTheLine) {
  TempDir dir;
  const std::string head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  struct Case {
    std::string content, expected;
  } cases[] = {
      {"$MeshFormat\n4.1 1 8\n", "c0.msh:2: binary .msh files are not supported"},
      {"$MeshFormat\n3.0 0 8\n$EndMeshFormat\n", "c1.msh:2: expected MSH version 4.1 or 2.2"},
      {head + "$Nodes\n1 1 1 1\n3 1 0 1\n1\n0 0 zz\n", "c2.msh:8: expected a coordinate, got 'zz'"},
      {head + "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n"
              "$Elements\n1 1 1 1\n3 1 5 1\n1 1 2 3 4 1 2 3 4\n$EndElements\n",
       "element type 5 is not a tetrahedron"},
      {head + "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n"
              "$Elements\n1 1 1 1\n3 1 4 1\n1 1 2 3 9\n$EndElements\n",
       "c4.msh:19: element refers to node 9, which is not in $Nodes"},
      {head + "$Nodes\n1 1 1 1\n3 1 0 1\n1\n0 0 0\n$EndNodes\n$Elements\n0 0 0 0\n$EndElements\n",
       "the file holds no tetrahedra"},
      {head + "$Nodes\n1 1 1 1\n3 1 0 1\n1\n0 0 0\n$EndElement\n",
       "c6.msh:9: expected $EndNodes, got '$EndElement'"},
      {head + "$Comments\nnever closed\n", "unexpected end of file, expected $EndComments"},
      {"hello\n", "c8.msh:1: expected a section such as $Nodes"},
  };
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    std::string name = "c";
    name.append(std::to_string(i)).append(".msh");
    const std::string e = read_error(dir.write(name, cases[i].content));
    EXPECT_NE(e.find(cases[i].expected), std::string::npos) << i << ": " << e;
  }
}

TEST(ReadMeditMesh, TetrahedraTrianglesAndSkippedSections) {
  TempDir dir;
  const std::string path = dir.write(
      "a.mesh",
      "MeshVersionFormatted 2\nDimension\n3\n# a comment\nVertices\n5\n0 0 0 1\n1 0 0 1\n"
      "0 1 0 1\n0 0 1 1\n1 1 1 0\nEdges\n1\n1 2 0\nTriangles\n1\n1 3 2 6\n"
      "Quadrilaterals\n1\n1 2 3 4 0\nTetrahedra\n2\n1 2 3 4 3\n2 3 4 5 4\nCorners\n1\n1\nEnd\n");
  BoundaryFaces faces;
  TetMesh m = delmesh::io::read_mesh(path, &faces);
  ASSERT_EQ(m.num_tet_slots(), 2u);
  EXPECT_EQ(m.tet_region[0], 3);
  EXPECT_EQ(m.tet_region[1], 4);
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_EQ(faces.marker[0], 6);
  EXPECT_NE(faces.face[0], delmesh::kNone);

  std::string e = read_error(dir.write("surf.mesh",
                                       "MeshVersionFormatted 1\nDimension 3\n"
                                       "Vertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"
                                       "Triangles\n1\n1 2 3 0\nEnd\n"));
  EXPECT_NE(e.find("no `Tetrahedra`"), std::string::npos) << e;
  e = read_error(dir.write("bad.mesh",
                           "MeshVersionFormatted 1\nDimension 3\nVertices\n4\n0 0 0 0\n"
                           "1 0 0 0\n0 1 0 0\n0 0 1 0\nTetrahedra\n1\n1 2 3 5 0\n"));
  EXPECT_NE(e.find("bad.mesh:11: vertex index 5 is out of range"), std::string::npos) << e;
}
