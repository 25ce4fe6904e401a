/// Boundary-face extraction and the Gmsh MSH 4.1, Medit .mesh and TetGen .face writers: files
/// parsed back by small parsers written here (counts, numbering, orientation, markers), and by
/// meshio and gmsh when they are installed.

#include "delmesh/io/mesh_writers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "delmesh/delaunay/delaunay.hpp"
#include "delmesh/io/error.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "io/temp_dir.hpp"

namespace delmesh::io {
namespace {

using delmesh::testing::TempDir;

/// Six times the signed volume of (a, b, c, d), in plain doubles (the test meshes are far from
/// degenerate).
double volume6(const double* a, const double* b, const double* c, const double* d) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

/// The unit cube cut into 5 tets: the central tet on the even corners (region 2) and one tet
/// per odd corner (region 1). No adjacency, as read_mesh returns meshes.
TetMesh cube5(bool regions) {
  TetMesh m;
  for (int i = 0; i < 8; ++i) {
    const double p[3] = {double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)};
    m.add_vertex(p);
  }
  const VertexId tets[5][4] = {
      {0, 3, 5, 6}, {1, 0, 3, 5}, {2, 0, 3, 6}, {4, 0, 5, 6}, {7, 3, 5, 6}};
  for (const auto& t : tets) {
    VertexId v[4] = {t[0], t[1], t[2], t[3]};
    if (volume6(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])) < 0)
      std::swap(v[2], v[3]);
    m.new_tet(v[0], v[1], v[2], v[3]);
  }
  if (regions) m.tet_region = {2, 1, 1, 1, 1};
  return m;
}

TetMesh random_delaunay(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> xyz(3 * n);
  for (double& x : xyz) x = u(rng);
  return delaunay(xyz).mesh;
}

double tets_volume6(const TetMesh& m) {
  double s = 0;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    s += volume6(m.point(m.vertex(t, 0)), m.point(m.vertex(t, 1)), m.point(m.vertex(t, 2)),
                 m.point(m.vertex(t, 3)));
  }
  return s;
}

/// Checks that the faces with `marker` close a surface oriented outward (every directed edge
/// once, its reverse once) and returns six times the volume it encloses.
double closed_surface_volume6(const TetMesh& m, const BoundaryFaces& b, int marker) {
  std::map<std::pair<VertexId, VertexId>, int> edges;
  const double origin[3] = {0, 0, 0};
  double s = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.marker[i] != marker) continue;
    const VertexId* t = &b.tri[3 * i];
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
    s += volume6(origin, m.point(t[0]), m.point(t[1]), m.point(t[2]));
  }
  for (const auto& [e, count] : edges) {
    EXPECT_EQ(count, 1) << e.first << "-" << e.second;
    auto rev = edges.find({e.second, e.first});
    EXPECT_TRUE(rev != edges.end() && rev->second == 1) << e.first << "-" << e.second;
  }
  return s;
}

/// Every face is counterclockwise seen from outside the tet it was taken from.
void expect_faces_outward_of_their_tets(const TetMesh& m, const BoundaryFaces& b) {
  for (std::size_t i = 0; i < b.size(); ++i) {
    const TetId t = b.face[i] >> 2;
    const int f = int(b.face[i] & 3);
    const VertexId* tri = &b.tri[3 * i];
    EXPECT_LT(volume6(m.point(tri[0]), m.point(tri[1]), m.point(tri[2]), m.point(m.vertex(t, f))),
              0.0);
  }
}

TEST(BoundaryFaces, CubeWithTwoRegions) {
  TetMesh m = cube5(true);
  BoundaryFaces b = boundary_faces(m);
  ASSERT_EQ(b.size(), 16u);
  EXPECT_EQ(std::count(b.marker.begin(), b.marker.end(), kHullMarker), 12);
  EXPECT_EQ(std::count(b.marker.begin(), b.marker.end(), kInterfaceMarker), 4);
  EXPECT_DOUBLE_EQ(closed_surface_volume6(m, b, kHullMarker), 6.0);
  expect_faces_outward_of_their_tets(m, b);
  for (std::size_t i = 0; i < b.size(); ++i) {
    // Interfaces are taken from the lower region (the corner tets), hull faces from corners too.
    EXPECT_NE(b.face[i] >> 2, 0u);
  }
  // The interfaces are the faces of the central tet, pointing into it.
  double inner = 0;
  const double origin[3] = {0, 0, 0};
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.marker[i] != kInterfaceMarker) continue;
    inner += volume6(origin, m.point(b.tri[3 * i]), m.point(b.tri[3 * i + 1]),
                     m.point(b.tri[3 * i + 2]));
  }
  EXPECT_DOUBLE_EQ(inner, -2.0);  // the central tet has volume 1/3
}

TEST(BoundaryFaces, NoRegionsAndGivenMarkers) {
  TetMesh m = cube5(false);
  BoundaryFaces b = boundary_faces(m);
  ASSERT_EQ(b.size(), 12u);
  EXPECT_DOUBLE_EQ(closed_surface_volume6(m, b, kHullMarker), 6.0);
  std::vector<int> markers(4 * m.num_tet_slots());
  for (std::size_t h = 0; h < markers.size(); ++h) markers[h] = int(h) + 100;
  BoundaryFaces given = boundary_faces(m, markers);
  ASSERT_EQ(given.size(), 12u);
  for (std::size_t i = 0; i < given.size(); ++i)
    EXPECT_EQ(given.marker[i], int(given.face[i]) + 100);
  EXPECT_THROW(boundary_faces(m, std::vector<int>(3, 0)), std::runtime_error);
}

TEST(BoundaryFaces, DelaunayAdjacencyAndMatchingAgree) {
  TetMesh m = random_delaunay(1000, 7);
  BoundaryFaces b = boundary_faces(m);
  ASSERT_GT(b.size(), 20u);
  EXPECT_NEAR(closed_surface_volume6(m, b, kHullMarker), tets_volume6(m), 1e-9);
  expect_faces_outward_of_their_tets(m, b);
  TetMesh bare = m;
  std::fill(bare.tet_adjacent.begin(), bare.tet_adjacent.end(), kNone);
  BoundaryFaces c = boundary_faces(bare);
  EXPECT_EQ(b.tri, c.tri);
  EXPECT_EQ(b.marker, c.marker);
  EXPECT_EQ(b.face, c.face);
  // Two regions split by the plane x = 0: the interface appears once per split face pair.
  std::size_t n_interface_expected = 0;
  m.tet_region.assign(m.num_tet_slots(), 0);
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    m.tet_region[t] = m.point(m.vertex(t, 0))[0] < 0 ? 1 : 2;
  }
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    for (int f = 0; f < 4; ++f) {
      const TetId n = m.adjacent(t, f) >> 2;
      if (!m.is_ghost(n) && m.tet_region[t] == 1 && m.tet_region[n] == 2) ++n_interface_expected;
    }
  }
  BoundaryFaces r = boundary_faces(m);
  EXPECT_EQ(std::size_t(std::count(r.marker.begin(), r.marker.end(), kInterfaceMarker)),
            n_interface_expected);
  EXPECT_EQ(std::size_t(std::count(r.marker.begin(), r.marker.end(), kHullMarker)), b.size());
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// What the small parsers below extract from a file.
struct Parsed {
  std::vector<double> coords;
  std::vector<std::size_t> tets;  ///< 1-based, 4 per tet
  std::vector<long> tet_ref;      ///< region (Medit ref, Gmsh physical tag)
  std::vector<std::size_t> tris;  ///< 1-based, 3 per triangle
  std::vector<long> tri_ref;
};

/// Gmsh MSH 4.1 ASCII with the structure write_msh produces, checked along the way.
Parsed parse_msh(const std::string& path) {
  Parsed p;
  std::istringstream in(slurp(path));
  std::string word;
  in >> word;
  EXPECT_EQ(word, "$MeshFormat");
  std::string version;
  int type = -1, size = -1;
  in >> version >> type >> size >> word;
  EXPECT_EQ(version, "4.1");
  EXPECT_EQ(type, 0);
  EXPECT_EQ(size, 8);
  EXPECT_EQ(word, "$EndMeshFormat");

  in >> word;
  EXPECT_EQ(word, "$PhysicalNames");
  std::size_t names = 0;
  in >> names;
  std::map<std::pair<int, long>, std::string> physical_names;
  for (std::size_t i = 0; i < names; ++i) {
    int dim = 0;
    long tag = 0;
    std::string name;
    in >> dim >> tag >> name;
    EXPECT_GT(tag, 0);
    EXPECT_TRUE(physical_names.emplace(std::make_pair(dim, tag), name).second);
  }
  in >> word;
  EXPECT_EQ(word, "$EndPhysicalNames");

  in >> word;
  EXPECT_EQ(word, "$Entities");
  std::size_t counts[4] = {};
  for (auto& c : counts) in >> c;
  EXPECT_EQ(counts[0], 0u);
  EXPECT_EQ(counts[1], 0u);
  std::map<std::pair<int, int>, long> entity_physical;
  for (int dim = 2; dim <= 3; ++dim) {
    for (std::size_t i = 0; i < counts[dim]; ++i) {
      int tag = 0;
      double box[6];
      std::size_t nphys = 0, nbound = 0;
      long phys = 0;
      in >> tag;
      for (double& x : box) in >> x;
      in >> nphys;
      EXPECT_EQ(nphys, 1u);
      in >> phys >> nbound;
      EXPECT_EQ(nbound, 0u);
      EXPECT_EQ(tag, int(i + 1));
      EXPECT_TRUE(physical_names.count({dim, phys})) << dim << " " << phys;
      entity_physical[{dim, tag}] = phys;
      for (int k = 0; k < 3; ++k) EXPECT_LE(box[k], box[3 + k]);
    }
  }
  in >> word;
  EXPECT_EQ(word, "$EndEntities");

  in >> word;
  EXPECT_EQ(word, "$Nodes");
  std::size_t blocks = 0, num_nodes = 0, min_tag = 0, max_tag = 0;
  in >> blocks >> num_nodes >> min_tag >> max_tag;
  EXPECT_EQ(blocks, 1u);
  EXPECT_EQ(min_tag, 1u);
  EXPECT_EQ(max_tag, num_nodes);
  int edim = 0, etag = 0, parametric = -1;
  std::size_t in_block = 0;
  in >> edim >> etag >> parametric >> in_block;
  EXPECT_EQ(edim, 3);
  EXPECT_TRUE(entity_physical.count({edim, etag}));
  EXPECT_EQ(parametric, 0);
  EXPECT_EQ(in_block, num_nodes);
  for (std::size_t i = 0; i < num_nodes; ++i) {
    std::size_t tag = 0;
    in >> tag;
    EXPECT_EQ(tag, i + 1);
  }
  p.coords.resize(3 * num_nodes);
  for (double& x : p.coords) in >> x;
  in >> word;
  EXPECT_EQ(word, "$EndNodes");

  in >> word;
  EXPECT_EQ(word, "$Elements");
  std::size_t num_elements = 0;
  in >> blocks >> num_elements >> min_tag >> max_tag;
  EXPECT_EQ(min_tag, num_elements == 0 ? 0u : 1u);
  EXPECT_EQ(max_tag, num_elements);
  std::size_t next_tag = 1;
  for (std::size_t b = 0; b < blocks; ++b) {
    int elem_type = 0;
    in >> edim >> etag >> elem_type >> in_block;
    EXPECT_EQ(elem_type, edim == 3 ? 4 : 2);
    const long phys = entity_physical.at({edim, etag});
    for (std::size_t i = 0; i < in_block; ++i) {
      std::size_t tag = 0;
      in >> tag;
      EXPECT_EQ(tag, next_tag++);
      for (int k = 0; k < (edim == 3 ? 4 : 3); ++k) {
        std::size_t v = 0;
        in >> v;
        EXPECT_GE(v, 1u);
        EXPECT_LE(v, num_nodes);
        (edim == 3 ? p.tets : p.tris).push_back(v);
      }
      (edim == 3 ? p.tet_ref : p.tri_ref).push_back(phys);
    }
  }
  EXPECT_EQ(next_tag, num_elements + 1);
  in >> word;
  EXPECT_EQ(word, "$EndElements");
  EXPECT_FALSE(in >> word);
  return p;
}

/// Medit .mesh ASCII as write_medit writes it.
Parsed parse_medit(const std::string& path) {
  Parsed p;
  std::istringstream in(slurp(path));
  std::string word;
  int value = 0;
  in >> word >> value;
  EXPECT_EQ(word, "MeshVersionFormatted");
  EXPECT_EQ(value, 2);
  in >> word >> value;
  EXPECT_EQ(word, "Dimension");
  EXPECT_EQ(value, 3);
  std::size_t n = 0;
  in >> word >> n;
  EXPECT_EQ(word, "Vertices");
  for (std::size_t i = 0; i < n; ++i) {
    double x[3];
    long ref = 0;
    in >> x[0] >> x[1] >> x[2] >> ref;
    p.coords.insert(p.coords.end(), x, x + 3);
  }
  in >> word >> n;
  EXPECT_EQ(word, "Triangles");
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t v[3];
    long ref = 0;
    in >> v[0] >> v[1] >> v[2] >> ref;
    p.tris.insert(p.tris.end(), v, v + 3);
    p.tri_ref.push_back(ref);
  }
  in >> word >> n;
  EXPECT_EQ(word, "Tetrahedra");
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t v[4];
    long ref = 0;
    in >> v[0] >> v[1] >> v[2] >> v[3] >> ref;
    p.tets.insert(p.tets.end(), v, v + 4);
    p.tet_ref.push_back(ref);
  }
  in >> word;
  EXPECT_EQ(word, "End");
  EXPECT_FALSE(in >> word);
  return p;
}

/// Compares a parsed file with the mesh: same coordinates (bit for bit), the live real tets in
/// slot order (positively oriented), the boundary faces in order.
void expect_matches(const TetMesh& m, const Parsed& p, bool tets_grouped_by_region) {
  EXPECT_EQ(p.coords, m.coords);
  std::vector<std::size_t> tets;
  std::vector<std::pair<long, std::vector<std::size_t>>> by_region;
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (m.is_deleted(t) || m.is_ghost(t)) continue;
    std::vector<std::size_t> v;
    for (int i = 0; i < 4; ++i) v.push_back(std::size_t(m.vertex(t, i)) + 1);
    by_region.push_back({m.tet_region.empty() ? 1 : m.tet_region[t], v});
  }
  if (tets_grouped_by_region) {
    std::stable_sort(by_region.begin(), by_region.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  for (const auto& [r, v] : by_region) tets.insert(tets.end(), v.begin(), v.end());
  EXPECT_EQ(p.tets, tets);
  for (std::size_t i = 0; i < p.tets.size() / 4; ++i) {
    const std::size_t* v = &p.tets[4 * i];
    EXPECT_GT(volume6(m.point(VertexId(v[0] - 1)), m.point(VertexId(v[1] - 1)),
                      m.point(VertexId(v[2] - 1)), m.point(VertexId(v[3] - 1))),
              0.0);
  }
  const BoundaryFaces b = boundary_faces(m);
  EXPECT_EQ(p.tris.size(), b.tri.size());
  std::multiset<std::vector<std::size_t>> want, got;
  for (std::size_t i = 0; i < b.size(); ++i) {
    want.insert({b.tri[3 * i] + 1u, b.tri[3 * i + 1] + 1u, b.tri[3 * i + 2] + 1u});
  }
  for (std::size_t i = 0; i < p.tris.size() / 3; ++i) {
    got.insert({p.tris[3 * i], p.tris[3 * i + 1], p.tris[3 * i + 2]});
  }
  EXPECT_EQ(got, want);
}

TEST(WriteMsh, CubeWithTwoRegions) {
  TempDir dir;
  TetMesh m = cube5(true);
  write_msh(m, dir.file("cube.msh"));
  Parsed p = parse_msh(dir.file("cube.msh"));
  expect_matches(m, p, true);
  EXPECT_EQ(p.tet_ref, (std::vector<long>{1, 1, 1, 1, 2}));
  // Markers 0 and -1 are not valid Gmsh tags: physical tags are the indices 1 (marker -1), 2 (0).
  EXPECT_EQ(std::count(p.tri_ref.begin(), p.tri_ref.end(), 1), 4);
  EXPECT_EQ(std::count(p.tri_ref.begin(), p.tri_ref.end(), 2), 12);
  const std::string text = slurp(dir.file("cube.msh"));
  EXPECT_NE(text.find("3 2 \"region_2\""), std::string::npos) << text;
  EXPECT_NE(text.find("2 2 \"boundary_0\""), std::string::npos) << text;
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"cube.msh"}));
}

TEST(WriteMsh, DelaunayWithGivenFaces) {
  TempDir dir;
  TetMesh m = random_delaunay(1000, 3);
  write_msh(m, dir.file("d.msh"));
  Parsed p = parse_msh(dir.file("d.msh"));
  expect_matches(m, p, true);
  EXPECT_EQ(std::set<long>(p.tet_ref.begin(), p.tet_ref.end()), std::set<long>{1});

  BoundaryFaces b = boundary_faces(m);
  for (std::size_t i = 0; i < b.size(); ++i) b.marker[i] = 5 + int(i % 2);
  write_msh(m, dir.file("e.msh"), &b);
  Parsed q = parse_msh(dir.file("e.msh"));
  EXPECT_EQ(std::set<long>(q.tri_ref.begin(), q.tri_ref.end()), (std::set<long>{5, 6}));
}

TEST(WriteMedit, CubeAndDelaunay) {
  TempDir dir;
  TetMesh m = cube5(true);
  write_medit(m, dir.file("cube.mesh"));
  Parsed p = parse_medit(dir.file("cube.mesh"));
  expect_matches(m, p, false);
  EXPECT_EQ(p.tet_ref, (std::vector<long>{2, 1, 1, 1, 1}));
  EXPECT_EQ(std::count(p.tri_ref.begin(), p.tri_ref.end(), kInterfaceMarker), 4);
  EXPECT_EQ(std::count(p.tri_ref.begin(), p.tri_ref.end(), kHullMarker), 12);

  TetMesh d = random_delaunay(1000, 5);
  write_medit(d, dir.file("d.mesh"));
  Parsed q = parse_medit(dir.file("d.mesh"));
  expect_matches(d, q, false);
  EXPECT_EQ(std::set<long>(q.tet_ref.begin(), q.tet_ref.end()), std::set<long>{1});
}

TEST(WriteTetgenFace, ThroughWriteMesh) {
  TempDir dir;
  TetMesh m = cube5(true);
  write_mesh(m, dir.file("cube.face"));
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"cube.node", "cube.ele", "cube.face"}));
  std::istringstream in(slurp(dir.file("cube.face")));
  std::size_t n = 0;
  int has_markers = 0;
  in >> n >> has_markers;
  ASSERT_EQ(n, 16u);
  EXPECT_EQ(has_markers, 1);
  const BoundaryFaces b = boundary_faces(m);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t idx = 0, v[3];
    int marker = 0;
    in >> idx >> v[0] >> v[1] >> v[2] >> marker;
    EXPECT_EQ(idx, i + 1);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(v[k], b.tri[3 * i + k] + 1u);
    EXPECT_EQ(marker, b.marker[i]);
  }
  // The .node/.ele pair is the usual one and reads back (also through the .face name).
  TetMesh back = read_mesh(dir.file("cube.face"));
  EXPECT_EQ(back.coords, m.coords);
  EXPECT_EQ(back.tet_region, m.tet_region);
  // Without .face, -o out.ele keeps writing only the pair.
  write_mesh(m, dir.file("other.ele"));
  EXPECT_EQ(dir.entries().count("other.face"), 0u);
}

TEST(MeshWriters, DispatchAndErrors) {
  EXPECT_EQ(mesh_format_for("a.MSH"), MeshFormat::Gmsh);
  EXPECT_EQ(mesh_format_for("a.mesh"), MeshFormat::Medit);
  EXPECT_EQ(mesh_format_for("a.face"), MeshFormat::TetGen);
  TempDir dir;
  TetMesh m = cube5(false);
  write_mesh(m, dir.file("c.msh"));
  write_mesh(m, dir.file("c.mesh"));
  EXPECT_EQ(parse_msh(dir.file("c.msh")).tris.size(), 36u);
  EXPECT_EQ(parse_medit(dir.file("c.mesh")).tets.size(), 20u);
  // Both read back: the same tets (region 1 from the single volume group).
  for (const char* f : {"c.msh", "c.mesh"}) {
    const TetMesh back = read_mesh(dir.file(f));
    EXPECT_EQ(back.tet_vertices, m.tet_vertices) << f;
    EXPECT_EQ(back.tet_region, std::vector<std::int32_t>(m.num_tet_slots(), 1)) << f;
  }
  // A missing directory: WriteError and nothing left behind.
  EXPECT_THROW(write_msh(m, dir.file("no/such/c.msh")), WriteError);
  EXPECT_THROW(write_medit(m, dir.file("no/such/c.mesh")), WriteError);
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"c.msh", "c.mesh"}));
  // Bad region array and bad given faces.
  TetMesh bad = m;
  bad.tet_region = {1, 2};
  EXPECT_THROW(write_msh(bad, dir.file("bad.msh")), WriteError);
  BoundaryFaces wrong;
  wrong.tri = {0, 1, 99};
  wrong.marker = {0};
  wrong.face = {0};
  EXPECT_THROW(write_medit(m, dir.file("bad.mesh"), &wrong), WriteError);
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"c.msh", "c.mesh"}));
}

/// Runs `command` through the shell; true when it exits with 0.
bool run(const std::string& command) {
  return std::system(command.c_str()) == 0;
}

TEST(MeshWriters, ReadByMeshio) {
  if (!run("/usr/bin/python3 -c 'import meshio' >/dev/null 2>&1")) {
    GTEST_SKIP() << "meshio is not installed for /usr/bin/python3";
  }
  TempDir dir;
  TetMesh m = random_delaunay(1000, 11);
  m.tet_region.assign(m.num_tet_slots(), 0);
  for (TetId t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.is_deleted(t) && !m.is_ghost(t))
      m.tet_region[t] = m.point(m.vertex(t, 0))[2] < 0 ? 3 : 4;
  }
  const BoundaryFaces b = boundary_faces(m);
  write_msh(m, dir.file("m.msh"));
  write_medit(m, dir.file("m.mesh"));
  const std::string script = dir.write("count.py", R"(import sys, meshio
for name in sys.argv[2:]:
    mesh = meshio.read(name)
    tets = sum(len(c.data) for c in mesh.cells if c.type == "tetra")
    tris = sum(len(c.data) for c in mesh.cells if c.type == "triangle")
    with open(sys.argv[1], "a") as out:
        out.write("%d %d %d\n" % (len(mesh.points), tets, tris))
)");
  const std::string out = dir.file("counts.txt");
  ASSERT_TRUE(run("/usr/bin/python3 " + script + " " + out + " " + dir.file("m.msh") + " " +
                  dir.file("m.mesh")));
  std::istringstream in(slurp(out));
  for (int file = 0; file < 2; ++file) {
    std::size_t points = 0, tets = 0, tris = 0;
    ASSERT_TRUE(in >> points >> tets >> tris) << "file " << file;
    EXPECT_EQ(points, m.num_vertices()) << "file " << file;
    EXPECT_EQ(tets, m.num_real_tets()) << "file " << file;
    EXPECT_EQ(tris, b.size()) << "file " << file;
  }
}

/// Element counts by Gmsh element type in an MSH 4.1 ASCII file written by any program.
std::map<int, std::size_t> msh_element_counts(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string word;
  while (in >> word && word != "$Elements") {
  }
  std::map<int, std::size_t> counts;
  std::size_t blocks = 0, total = 0, min_tag = 0, max_tag = 0;
  in >> blocks >> total >> min_tag >> max_tag;
  std::string line;
  for (std::size_t b = 0; b < blocks && in; ++b) {
    int dim = 0, entity = 0, type = 0;
    std::size_t n = 0;
    in >> dim >> entity >> type >> n;
    counts[type] += n;
    std::getline(in, line);
    for (std::size_t i = 0; i < n; ++i) std::getline(in, line);
  }
  return counts;
}

TEST(MeshWriters, CheckedByGmsh) {
  if (!run("command -v gmsh >/dev/null 2>&1")) GTEST_SKIP() << "gmsh is not installed";
  TempDir dir;
  const TetMesh cube = cube5(true);
  const TetMesh random = random_delaunay(1000, 13);
  write_msh(cube, dir.file("cube.msh"));
  write_msh(random, dir.file("d.msh"));
  for (const auto& [name, mesh] : {std::pair{"cube", &cube}, std::pair{"d", &random}}) {
    const std::string in = dir.file(std::string(name) + ".msh");
    const std::string again = dir.file(std::string(name) + "_gmsh.msh");
    // Gmsh reads the file and writes it again in its own MSH 4.1: the element counts survive.
    ASSERT_TRUE(run("gmsh " + in + " -0 -format msh41 -o " + again + " >/dev/null 2>&1")) << name;
    const auto counts = msh_element_counts(again);
    EXPECT_EQ(counts.count(4) ? counts.at(4) : 0, mesh->num_real_tets()) << name;
    EXPECT_EQ(counts.count(2) ? counts.at(2) : 0, boundary_faces(*mesh).size()) << name;
  }
}

}  // namespace
}  // namespace delmesh::io
