/// `delmesh` on the inputs users bring and the forms they type: -q's value forms, --size with a
/// number, PLY triangle strips, CAD polygons that are not exactly planar, and every mesh format
/// `mesh -o` writes read back by `quality` and `convert` with its tets, regions and markers.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "apps/cli_run.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/mesh_writers.hpp"
#include "delmesh/mesh/check.hpp"
#include "io/temp_dir.hpp"

namespace {

using delmesh::testing::TempDir;
using Outcome = delmesh::testing::CliOutcome;
const std::string kData = DELMESH_TEST_DATA;

Outcome run(const TempDir& dir, const std::vector<std::string>& args) {
  return delmesh::testing::run_cli(dir, args, "/dev/null", dir.path().string());
}

/// `expr` evaluated by python3 on the JSON document `json` (as `d`).
std::string json_eval(const TempDir& dir, const std::string& json, const std::string& expr) {
  const std::string doc = dir.write("robust_report.json", json);
  const std::string script =
      dir.write("robust_eval.py",
                "import json, sys\nd = json.load(open(sys.argv[1]))\nprint(" + expr + ")\n");
  const std::string log = dir.file("robust_eval.log");
  const std::string cmd = "/usr/bin/python3 " + delmesh::testing::shell_quote(script) + " " +
                          delmesh::testing::shell_quote(doc) + " >" +
                          delmesh::testing::shell_quote(log) + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::string out = delmesh::testing::slurp(log);
  while (!out.empty() && out.back() == '\n') out.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "python failed: " + out;
  return out;
}

/// Whether this build meshes (volume layer) and refines (refine layer).
bool can_refine(const TempDir& dir) {
  const Outcome m =
      run(dir, {"mesh", kData + "/tristrip_box.ply", "--radius-edge", "2", "--quiet"});
  return m.err.find("not part of this build") == std::string::npos;
}
#define REQUIRE_REFINE(dir) \
  if (!can_refine(dir)) GTEST_SKIP() << "delmesh built without the volume or refine layer"

double longest_edge(const delmesh::TetMesh& m) {
  double longest = 0;
  for (delmesh::TetId t = 0; t < m.num_tet_slots(); ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double* a = m.point(m.vertex(t, i));
        const double* b = m.point(m.vertex(t, j));
        longest = std::max(longest, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
      }
  return longest;
}

/// Two unit cubes sharing the face x = 1 (.poly): outer faces markers 1 and 2, the shared face
/// 3; regions 10 and 20.
std::string two_boxes_poly() {
  auto id = [](int x, int y, int z) { return 1 + x + 3 * y + 6 * z; };
  std::ostringstream s;
  s << "12 3 0 0\n";
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x) s << id(x, y, z) << ' ' << x << ' ' << y << ' ' << z << '\n';
  std::vector<std::pair<std::array<int, 4>, int>> facets;
  for (int c = 0; c < 2; ++c) {
    const int m = c + 1, x0 = c, x1 = c + 1, xo = c == 0 ? 0 : 2;
    facets.push_back({{id(x0, 0, 0), id(x0, 1, 0), id(x1, 1, 0), id(x1, 0, 0)}, m});
    facets.push_back({{id(x0, 0, 1), id(x1, 0, 1), id(x1, 1, 1), id(x0, 1, 1)}, m});
    facets.push_back({{id(x0, 0, 0), id(x1, 0, 0), id(x1, 0, 1), id(x0, 0, 1)}, m});
    facets.push_back({{id(x0, 1, 0), id(x0, 1, 1), id(x1, 1, 1), id(x1, 1, 0)}, m});
    facets.push_back({{id(xo, 0, 0), id(xo, 1, 0), id(xo, 1, 1), id(xo, 0, 1)}, m});
  }
  facets.push_back({{id(1, 0, 0), id(1, 1, 0), id(1, 1, 1), id(1, 0, 1)}, 3});
  s << facets.size() << " 1\n";
  for (const auto& [loop, marker] : facets)
    s << "1 0 " << marker << "\n4 " << loop[0] << ' ' << loop[1] << ' ' << loop[2] << ' ' << loop[3]
      << '\n';
  s << "0\n2\n1 0.5 0.5 0.5 10\n2 1.5 0.5 0.5 20\n";
  return s.str();
}

/// A mesh file's content in a form independent of the format: tets (sorted vertex ids) with
/// their region, boundary triangles (sorted vertex ids) with their marker.
struct Content {
  std::vector<std::pair<std::array<delmesh::VertexId, 4>, int>> tets;
  std::vector<std::pair<std::array<delmesh::VertexId, 3>, int>> faces;
  std::size_t vertices = 0;
  bool operator==(const Content&) const = default;
};

Content content_of(const std::string& path) {
  delmesh::io::BoundaryFaces faces;
  const delmesh::TetMesh m = delmesh::io::read_mesh(path, &faces);
  EXPECT_TRUE(delmesh::check(m, delmesh::CheckLevel::Geometry).ok()) << path;
  Content c;
  c.vertices = m.num_vertices();
  for (delmesh::TetId t = 0; t < m.num_tet_slots(); ++t) {
    std::array<delmesh::VertexId, 4> v{m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2),
                                       m.vertex(t, 3)};
    std::sort(v.begin(), v.end());
    c.tets.push_back({v, m.tet_region.empty() ? 0 : m.tet_region[t]});
  }
  for (std::size_t i = 0; i < faces.size(); ++i) {
    std::array<delmesh::VertexId, 3> v{faces.tri[3 * i], faces.tri[3 * i + 1],
                                       faces.tri[3 * i + 2]};
    std::sort(v.begin(), v.end());
    c.faces.push_back({v, faces.marker[i]});
    EXPECT_NE(faces.face[i], delmesh::kNone)
        << path << ": boundary triangle " << i << " is no tet face";
  }
  std::sort(c.tets.begin(), c.tets.end());
  std::sort(c.faces.begin(), c.faces.end());
  return c;
}

}  // namespace

TEST(CliForms, QRatioBeforeOrAfterTheInput) {
  TempDir dir;
  REQUIRE_REFINE(dir);
  const std::string in = kData + "/tristrip_box.ply";
  const std::vector<std::pair<std::vector<std::string>, double>> forms = {
      {{"-q", "1.414", in}, 1.414},
      {{"-q1.414", in}, 1.414},
      {{in, "-q", "1.414"}, 1.414},
      {{in, "-q"}, 2.0},
      {{"-q", in}, 2.0},
      {{"-q", "3", in, "--json"}, 3.0}};
  for (const auto& [words, ratio] : forms) {
    std::vector<std::string> args{"mesh"};
    args.insert(args.end(), words.begin(), words.end());
    if (args.back() != "--json") args.push_back("--json");
    args.insert(args.end(), {"--quiet", "--no-improve", "--check"});
    const Outcome r = run(dir, args);
    ASSERT_EQ(r.code, 0) << words.front() << ' ' << r.err;
    EXPECT_EQ(
        json_eval(dir, r.out, "abs(d['radius_edge'] - " + std::to_string(ratio) + ") < 1e-12"),
        "True")
        << r.out;
    EXPECT_EQ(json_eval(dir, r.out, "d['valid'] and d['refine']['remaining_bad'] == 0"), "True");
  }
  // A word after -q that is not a number is an input: two inputs here, both meshed.
  const Outcome two = run(dir, {"mesh", "-q", in, kData + "/nearly_planar_box.off", "--quiet",
                                "--no-improve", "--json"});
  EXPECT_NE(two.code, 0);  // the two boxes overlap: refused by the input check, not by -q
  EXPECT_EQ(two.err.find("At Most"), std::string::npos) << two.err;
  EXPECT_EQ(two.err.find("-q"), std::string::npos) << two.err;
}

TEST(CliForms, ScalarSizeIsATargetEverywhere) {
  TempDir dir;
  REQUIRE_REFINE(dir);
  // A 2 x 1 x 1 box of six quads.
  const std::string box =
      dir.write("box.poly",
                "8 3 0 0\n1 0 0 0\n2 2 0 0\n3 0 1 0\n4 2 1 0\n5 0 0 1\n6 2 0 1\n7 0 1 1\n8 2 1 1\n"
                "6 0\n1\n4 1 3 4 2\n1\n4 5 6 8 7\n1\n4 1 2 6 5\n1\n4 3 7 8 4\n1\n4 1 5 7 3\n1\n"
                "4 2 4 8 6\n0\n0\n");
  for (double h : {0.5, 0.25}) {
    std::string out = std::to_string(h);
    out.append(".vtu");
    const Outcome r = run(dir, {"mesh", box, "--size", std::to_string(h), "--delaunay", "-o", out,
                                "--quiet", "--check", "--json"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(json_eval(dir, r.out, "d['valid'] and d['refine']['remaining_bad'] == 0"), "True");
    const delmesh::TetMesh m = delmesh::io::read_mesh(dir.file(out));
    const double longest = longest_edge(m);
    // Every tet's longest edge is at most H, and refinement does not overshoot by much: the
    // longest edge left is more than half of H.
    EXPECT_LE(longest, h * (1 + 1e-12)) << h;
    EXPECT_GT(longest, 0.5 * h) << h;
  }
  // Not a positive number: a file name, with the reader's message.
  const Outcome missing =
      run(dir, {"mesh", kData + "/tristrip_box.ply", "--size", "-1", "--quiet"});
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("-1"), std::string::npos) << missing.err;
}

TEST(CliInputs, TristripPlyMeshesAndChecks) {
  TempDir dir;
  REQUIRE_REFINE(dir);
  const Outcome r = run(dir, {"mesh", kData + "/tristrip_box.ply", "--check", "--json", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_eval(dir, r.out, "d['valid']"), "True");
  EXPECT_EQ(json_eval(dir, r.out, "abs(sum(g['volume'] for g in d['regions']) - 2) < 1e-12"),
            "True");
  // A PLY of points only: refused by name, not as "no region to mesh".
  const std::string pts = dir.write("points.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\n0 0 0\n1 0 "
                                    "0\n0 1 0\n0 0 1\n");
  const Outcome bad = run(dir, {"mesh", pts, "--quiet"});
  EXPECT_EQ(bad.code, 1) << bad.err;
  EXPECT_NE(bad.err.find("neither a `face` nor a `tristrips` element"), std::string::npos)
      << bad.err;
}

TEST(CliInputs, NonPlanarQuadsAreSplitUnlessStrict) {
  TempDir dir;
  REQUIRE_REFINE(dir);
  for (const char* name : {"nearly_planar_box.off", "nonplanar_box.off"}) {
    const std::string in = kData + "/" + name;
    const Outcome r = run(dir, {"mesh", in, "--check", "--json", "--quiet"});
    ASSERT_EQ(r.code, 0) << name << ": " << r.err;
    EXPECT_NE(r.err.find("non-planar polygons split into triangles"), std::string::npos) << r.err;
    // The top quad and the x = 2 quad are off their planes; the other four stay exact (moving
    // a corner along x keeps the y = 0 quad in its plane).
    EXPECT_EQ(json_eval(dir, r.out, "d['valid'] and d['nonplanar_polygons_split']"), "2") << name;
    const Outcome text = run(dir, {"mesh", in, "--quiet", "-q"});
    ASSERT_EQ(text.code, 0) << text.err;
    EXPECT_NE(text.out.find("2 non-planar polygons split into triangles"), std::string::npos)
        << text.out;
  }
  // Within the input check's tolerance the quads are accepted either way, but refinement puts
  // points into them in a plane their corners are not in: with --strict-planar the region
  // volume no longer matches the input's (the check fails), split it matches.
  const std::string near = kData + "/nearly_planar_box.off";
  EXPECT_EQ(run(dir, {"mesh", near, "--max-volume", "0.01", "--check", "--quiet"}).code, 0);
  const Outcome off_plane =
      run(dir, {"mesh", near, "--max-volume", "0.01", "--check", "--quiet", "--strict-planar"});
  EXPECT_EQ(off_plane.code, 4) << off_plane.err;
  EXPECT_NE(off_plane.err.find("region volume"), std::string::npos) << off_plane.err;
  // --strict-planar: beyond the tolerance, the box is refused naming its facets.
  const Outcome strict =
      run(dir, {"mesh", kData + "/nonplanar_box.off", "--strict-planar", "--quiet"});
  EXPECT_EQ(strict.code, 2) << strict.err;
  EXPECT_NE(strict.err.find("non-planar"), std::string::npos) << strict.err;
}

TEST(CliInputs, EveryWrittenFormatReadsBackWithRegionsAndMarkers) {
  TempDir dir;
  REQUIRE_REFINE(dir);
  const std::string poly = dir.write("boxes.poly", two_boxes_poly());
  const Outcome r = run(dir, {"mesh", poly, "-q1.414", "--max-volume", "0.01", "-o", "m.vtu", "-o",
                              "m.msh", "-o", "m.mesh", "-o", "m.face", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Content reference = content_of(dir.file("m.face"));
  EXPECT_GT(reference.tets.size(), 200u);
  std::set<int> regions, markers;
  for (const auto& t : reference.tets) regions.insert(t.second);
  for (const auto& f : reference.faces) markers.insert(f.second);
  EXPECT_EQ(regions, (std::set<int>{10, 20}));
  EXPECT_EQ(markers, (std::set<int>{1, 2, 3}));
  for (const char* in : {"m.vtu", "m.msh", "m.mesh", "m.face"}) {
    EXPECT_EQ(content_of(dir.file(in)), reference) << in;
    const Outcome q = run(dir, {"quality", in, "--json"});
    EXPECT_EQ(q.code, 0) << in << ": " << q.err;
    EXPECT_EQ(json_eval(dir, q.out, "d['num_tets']"), std::to_string(reference.tets.size())) << in;
    for (const char* out : {"c.vtu", "c.msh", "c.mesh", "c.face"}) {
      const Outcome c = run(dir, {"convert", in, out});
      ASSERT_EQ(c.code, 0) << in << " -> " << out << ": " << c.err;
      EXPECT_EQ(content_of(dir.file(out)), reference) << in << " -> " << out;
    }
  }
}

TEST(CliInputs, ReadsMeshioWrittenMshAndMesh) {
  TempDir dir;
  REQUIRE_REFINE(dir);
  if (std::system("/usr/bin/python3 -c 'import meshio' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-meshio not installed";
  const std::string poly = dir.write("boxes.poly", two_boxes_poly());
  ASSERT_EQ(run(dir, {"mesh", poly, "-q1.414", "-o", "m.vtu", "--quiet"}).code, 0);
  const Content reference = content_of(dir.file("m.vtu"));
  // meshio's own writers: Gmsh 2.2 with both cell blocks, 4.1 with the tets only (its 4.1
  // writer wants entity tags per node for several cell types), Medit with both.
  const std::string script =
      dir.write("foreign.py",
                "import meshio, sys\n"
                "d = sys.argv[1]\n"
                "m = meshio.read(d + '/m.vtu')\n"
                "reg, mark = m.cell_data['region'][0], m.cell_data['marker'][1]\n"
                "g = {'gmsh:physical': [reg, mark], 'gmsh:geometrical': [reg, mark]}\n"
                "meshio.write(d + '/f22.msh', meshio.Mesh(m.points, m.cells, cell_data=g),\n"
                "             file_format='gmsh22', binary=False)\n"
                "g = {'gmsh:physical': [reg], 'gmsh:geometrical': [reg]}\n"
                "meshio.write(d + '/f41.msh', meshio.Mesh(m.points, [m.cells[0]], cell_data=g),\n"
                "             file_format='gmsh', binary=False)\n"
                "meshio.write(d + '/f.mesh', meshio.Mesh(m.points, m.cells,\n"
                "             cell_data={'medit:ref': [reg, mark]}))\n");
  ASSERT_EQ(std::system(("/usr/bin/python3 " + delmesh::testing::shell_quote(script) + " " +
                         delmesh::testing::shell_quote(dir.path().string()))
                            .c_str()),
            0);
  EXPECT_EQ(content_of(dir.file("f22.msh")), reference);
  EXPECT_EQ(content_of(dir.file("f.mesh")), reference);
  // meshio's 4.1 writer puts every tet into one entity without $Entities: the regions are
  // not in the file, the tets are.
  auto vertex_sets = [](const Content& c) {
    std::vector<std::array<delmesh::VertexId, 4>> v;
    for (const auto& t : c.tets) v.push_back(t.first);
    std::sort(v.begin(), v.end());
    return v;
  };
  const Content f41 = content_of(dir.file("f41.msh"));
  EXPECT_EQ(vertex_sets(f41), vertex_sets(reference));
  EXPECT_TRUE(f41.faces.empty());
  for (const char* f : {"f22.msh", "f41.msh", "f.mesh"}) {
    EXPECT_EQ(run(dir, {"quality", f}).code, 0) << f;
  }
}
