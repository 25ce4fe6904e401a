/// `delmesh mesh` and `delmesh demo`, run as a user runs them: every output format written and
/// read back (delmesh's readers, meshio, Gmsh), the JSON report, the fills, several inputs and
/// extra points, and the errors for unusable input.

// GCC 12 reports -Wmaybe-uninitialized inside <regex> (std::function in the NFA states) when
// building with the sanitizers; a false positive in the library headers.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_run.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/mesh/check.hpp"
#include "io/temp_dir.hpp"

namespace {

using delmesh::testing::TempDir;

using Outcome = delmesh::testing::CliOutcome;
using delmesh::testing::slurp;
std::string quote(const std::string& s) {
  return delmesh::testing::shell_quote(s);
}

/// Runs `delmesh args...` in `cwd` (default: the directory) with stdout and stderr captured.
Outcome delmesh(const TempDir& dir, const std::vector<std::string>& args, std::string cwd = "") {
  return delmesh::testing::run_cli(dir, args, "/dev/null", cwd.empty() ? dir.path().string() : cwd);
}

bool have_meshio() {
  return std::system("/usr/bin/python3 -c 'import meshio' >/dev/null 2>&1") == 0;
}
bool have_gmsh() {
  return std::system("command -v gmsh >/dev/null 2>&1") == 0;
}

/// Runs a python3 script with `args`; returns its exit code, its output in `output`.
int python(const TempDir& dir, const std::string& script, const std::vector<std::string>& args,
           std::string* output = nullptr) {
  const std::string s = dir.file("check.py");
  {
    std::ofstream f(s);
    f << script;
  }
  std::string cmd = "/usr/bin/python3 " + quote(s);
  for (const std::string& a : args) cmd.append(" ").append(quote(a));
  const std::string log = dir.path().string() + ".py";
  cmd.append(" >").append(quote(log)).append(" 2>&1");
  const int status = std::system(cmd.c_str());
  if (output) *output = slurp(log);
  std::remove(log.c_str());
  std::remove(s.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Two unit cubes side by side sharing the face x = 1, as TetGen .poly: left outer faces marker
/// 1, right outer faces marker 2, the shared face marker 3; regions with attributes 10 and 20.
std::string two_cubes_poly() {
  auto id = [](int x, int y, int z) { return 1 + x + 3 * y + 6 * z; };
  std::ostringstream s;
  s << "12 3 0 0\n";
  for (int z = 0; z < 2; ++z) {
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 3; ++x) s << id(x, y, z) << ' ' << x << ' ' << y << ' ' << z << '\n';
    }
  }
  std::vector<std::pair<std::vector<int>, int>> facets;
  for (int c = 0; c < 2; ++c) {
    const int m = c + 1, x0 = c, x1 = c + 1;
    facets.push_back({{id(x0, 0, 0), id(x0, 1, 0), id(x1, 1, 0), id(x1, 0, 0)}, m});  // bottom
    facets.push_back({{id(x0, 0, 1), id(x1, 0, 1), id(x1, 1, 1), id(x0, 1, 1)}, m});  // top
    facets.push_back({{id(x0, 0, 0), id(x1, 0, 0), id(x1, 0, 1), id(x0, 0, 1)}, m});  // y = 0
    facets.push_back({{id(x0, 1, 0), id(x0, 1, 1), id(x1, 1, 1), id(x1, 1, 0)}, m});  // y = 1
    const int xo = c == 0 ? 0 : 2;  // the outer x face
    facets.push_back({{id(xo, 0, 0), id(xo, 1, 0), id(xo, 1, 1), id(xo, 0, 1)}, m});
  }
  facets.push_back({{id(1, 0, 0), id(1, 1, 0), id(1, 1, 1), id(1, 0, 1)}, 3});
  s << facets.size() << " 1\n";
  for (const auto& [loop, marker] : facets) {
    s << "1 0 " << marker << "\n4";
    for (int v : loop) s << ' ' << v;
    s << '\n';
  }
  s << "0\n2\n1 0.5 0.5 0.5 10\n2 1.5 0.5 0.5 20\n";
  return s.str();
}

/// A value of the --json object, through python: `expr` is evaluated with d = the object.
std::string json_value(const TempDir& dir, const std::string& json, const std::string& expr) {
  const std::string file = dir.write("report.json", json);
  std::string out;
  const int rc = python(dir,
                        "import json, sys\n"
                        "d = json.load(open(sys.argv[1]))\n"
                        "print(" +
                            expr + ")\n",
                        {file}, &out);
  std::remove(file.c_str());
  if (rc != 0) return "python failed: " + out;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

/// Tets per region of a mesh file read by delmesh.
std::map<int, std::size_t> tets_per_region(const delmesh::TetMesh& m) {
  std::map<int, std::size_t> n;
  for (delmesh::TetId t = 0; t < m.num_tet_slots(); ++t) {
    ++n[m.tet_region.empty() ? 0 : m.tet_region[t]];
  }
  return n;
}

TEST(MeshCommand, WritesEveryFormatAndReadsItBack) {
  TempDir dir;
  const std::string poly = dir.write("cubes.poly", two_cubes_poly());
  Outcome r = delmesh(dir, {"mesh", poly, "-o", "m.vtu", "-o", "m.msh", "-o", "m.mesh", "-o",
                            "m.face", "--check", "--json", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(json_value(dir, r.out, "d['valid']"), "True");
  EXPECT_EQ(json_value(dir, r.out, "[g['id'] for g in d['regions']]"), "[10, 20]");
  const std::size_t tets = std::stoul(json_value(dir, r.out, "d['tets']"));
  const std::size_t r10 = std::stoul(json_value(dir, r.out, "d['regions'][0]['tets']"));
  const std::size_t r20 = std::stoul(json_value(dir, r.out, "d['regions'][1]['tets']"));
  EXPECT_EQ(r10 + r20, tets);
  EXPECT_EQ(json_value(dir, r.out, "abs(d['regions'][0]['volume'] - 1) < 1e-12"), "True");
  EXPECT_EQ(json_value(dir, r.out, "len(d['outputs'])"), "6");

  // Only the files asked for (no temporaries), and delmesh reads back what it wrote.
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"cubes.poly", "m.vtu", "m.msh", "m.mesh",
                                                  "m.node", "m.ele", "m.face"}));
  for (const char* f : {"m.vtu", "m.ele"}) {
    const delmesh::TetMesh m = delmesh::io::read_mesh(dir.file(f));
    EXPECT_EQ(m.num_real_tets(), tets) << f;
    const std::map<int, std::size_t> per = tets_per_region(m);
    EXPECT_EQ(per, (std::map<int, std::size_t>{{10, r10}, {20, r20}})) << f;
    const delmesh::CheckResult valid = delmesh::check(m, delmesh::CheckLevel::Geometry);
    EXPECT_TRUE(valid.ok()) << f << ": " << valid.message();
  }
  // The .face file: the boundary with the facet markers 1, 2 (outer) and 3 (the shared face).
  std::istringstream face(slurp(dir.file("m.face")));
  std::size_t faces = 0, has_markers = 0;
  face >> faces >> has_markers;
  EXPECT_EQ(has_markers, 1u);
  std::set<int> markers;
  for (std::size_t i = 0; i < faces; ++i) {
    long idx, a, b, c;
    int marker;
    face >> idx >> a >> b >> c >> marker;
    markers.insert(marker);
  }
  EXPECT_EQ(markers, (std::set<int>{1, 2, 3}));

  if (!have_meshio()) GTEST_SKIP() << "python3-meshio not installed";
  const std::string script =
      "import sys, meshio\n"
      "tets, faces = int(sys.argv[1]), int(sys.argv[2])\n"
      "m = meshio.read(sys.argv[3])\n"
      "kinds = [c.type for c in m.cells]\n"
      "assert kinds == ['tetra', 'triangle'], kinds\n"
      "assert len(m.cells[0].data) == tets and len(m.cells[1].data) == faces\n"
      "reg, mark = m.cell_data['region'], m.cell_data['marker']\n"
      "assert set(reg[0]) == {10, 20} and set(reg[1]) == {0}, reg\n"
      "assert set(mark[0]) == {-1} and set(mark[1]) == {1, 2, 3}, mark\n"
      "assert list(reg[0]).count(10) == int(sys.argv[4])\n"
      "for f in sys.argv[5:]:\n"
      "    g = meshio.read(f)\n"
      "    n = sum(len(c.data) for c in g.cells if c.type == 'tetra')\n"
      "    t = sum(len(c.data) for c in g.cells if c.type == 'triangle')\n"
      "    assert (n, t) == (tets, faces), (f, n, t)\n";
  std::string out;
  EXPECT_EQ(python(dir, script,
                   {std::to_string(tets), std::to_string(faces), dir.file("m.vtu"),
                    std::to_string(r10), dir.file("m.msh"), dir.file("m.mesh")},
                   &out),
            0)
      << out;
  if (!have_gmsh()) GTEST_SKIP() << "gmsh not installed";
  const std::string cmd = "gmsh -check " + quote(dir.file("m.msh")) + " >" +
                          quote(dir.path().string() + ".gmsh") + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(dir.path().string() + ".gmsh");
  std::remove((dir.path().string() + ".gmsh").c_str());
}

TEST(MeshCommand, TextReportAndProgress) {
  TempDir dir;
  const std::string poly = dir.write("cubes.poly", two_cubes_poly());
  Outcome r = delmesh(dir, {"mesh", poly});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* label :
       {"input", "merged", "Steiner points", "surface", "vertices", "tetrahedra", "region 10",
        "region 20", "dihedral", "radius-edge", "total", "peak memory"}) {
    EXPECT_NE(r.out.find("\n  " + std::string(label) + " "), std::string::npos) << label;
  }
  // One progress line per stage, in order.
  std::size_t at = 0;
  for (const char* stage : {"read", "check", "surface", "classify", "fill", "quality"}) {
    const std::size_t p = r.err.find("delmesh: " + std::string(stage) + " ", at);
    EXPECT_NE(p, std::string::npos) << stage << "\n" << r.err;
    if (p != std::string::npos) at = p;
  }
  Outcome quiet = delmesh(dir, {"mesh", "--quiet", poly});
  EXPECT_EQ(quiet.code, 0);
  EXPECT_EQ(quiet.err, "");
}

TEST(MeshCommand, FrontFillGivesTheSameTets) {
  TempDir dir;
  std::vector<std::string> inputs = {dir.write("cubes.poly", two_cubes_poly())};
  const std::string example =
      std::string(DELMESH_SHARED_DATA) + "/tetgen-tests/tetgen/example.poly";
  if (std::filesystem::exists(example)) inputs.push_back(example);
  for (const std::string& in : inputs) {
    Outcome insert = delmesh(dir, {"mesh", in, "--json", "--quiet", "--check"});
    Outcome front = delmesh(dir, {"mesh", in, "--json", "--quiet", "--check", "--fill", "front"});
    ASSERT_EQ(insert.code, 0) << in << insert.err;
    ASSERT_EQ(front.code, 0) << in << front.err;
    EXPECT_EQ(json_value(dir, front.out, "d['fill']"), "front");
    for (const char* key : {"d['tets']", "d['vertices']", "[g['tets'] for g in d['regions']]"}) {
      EXPECT_EQ(json_value(dir, front.out, key), json_value(dir, insert.out, key))
          << in << " " << key;
    }
    EXPECT_EQ(json_value(dir, front.out, "d['valid']"), "True");
  }
}

/// Delaunay refinement: the bound met, the volumes kept, at least as many tets.
TEST(MeshCommand, Refinement) {
  TempDir dir;
  const std::string poly = dir.write("cubes.poly", two_cubes_poly());
  Outcome r = delmesh(dir, {"mesh", poly, "--radius-edge", "2", "--json", "--quiet", "--check"});
  ASSERT_EQ(r.code, 0) << r.err;
  Outcome plain = delmesh(dir, {"mesh", poly, "--json", "--quiet"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(json_value(dir, r.out, "d['valid']"), "True");
  EXPECT_EQ(
      json_value(dir, r.out,
                 "d['quality']['max_radius_edge'] <= 2 + 1e-9 or d['refine']['remaining_bad'] > 0"),
      "True");
  EXPECT_EQ(json_value(dir, r.out, "abs(sum(g['volume'] for g in d['regions']) - 2) < 1e-9"),
            "True");
  EXPECT_GE(std::stoul(json_value(dir, r.out, "d['tets']")),
            std::stoul(json_value(dir, plain.out, "d['tets']")));
  Outcome v = delmesh(dir, {"mesh", poly, "--max-volume", "0.01", "--json", "--quiet", "--check"});
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_EQ(json_value(dir, v.out, "d['valid'] and d['tets'] >= 200"), "True");
}

// --size: a TetGen .mtr of one target edge length per input point; --sliver-angle.
TEST(MeshCommand, SizeFileAndSliverAngle) {
  TempDir dir;
  const std::string poly = dir.write("cubes.poly", two_cubes_poly());
  std::string mtr = "12 1\n";
  for (int i = 0; i < 12; ++i) mtr += "0.3\n";
  const std::string sizes = dir.write("cubes.mtr", mtr);
  Outcome r = delmesh(dir, {"mesh", poly, "--size", sizes, "--delaunay", "--sliver-angle", "5",
                            "-o", "m.vtu", "--json", "--quiet", "--check"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_value(dir, r.out, "d['valid'] and d['refine']['remaining_bad'] == 0"), "True");
  const delmesh::TetMesh m = delmesh::io::read_mesh(dir.file("m.vtu"));
  double longest = 0;
  for (delmesh::TetId t = 0; t < m.num_tet_slots(); ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const double* a = m.point(m.vertex(t, i));
        const double* b = m.point(m.vertex(t, j));
        longest = std::max(longest,
                           std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                     (a[2] - b[2]) * (a[2] - b[2])));
      }
  EXPECT_LE(longest, 0.3 * (1 + 1e-12));
  EXPECT_GT(m.num_tet_slots(), 200u);

  const std::string short_file = dir.write("short.mtr", "3 1\n0.3\n0.3\n0.3\n");
  Outcome wrong = delmesh(dir, {"mesh", poly, "--size", short_file, "--quiet"});
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.err.find("--size gives 3 sizes for 12 input points"), std::string::npos)
      << wrong.err;
  const std::string bad = dir.write("bad.mtr", "2 1\n0.3\nx\n");
  Outcome malformed = delmesh(dir, {"mesh", poly, "--size", bad, "--quiet"});
  EXPECT_NE(malformed.code, 0);
  EXPECT_NE(malformed.err.find("bad.mtr:3:"), std::string::npos) << malformed.err;
}

TEST(MeshCommand, ExtraPoints) {
  TempDir dir;
  const std::string poly = dir.write("cubes.poly", two_cubes_poly());
  const std::string node =
      dir.write("cubes.a.node", "4 3 0 0\n1 0.3 0.3 0.3\n2 0.7 0.4 0.6\n3 1.5 0.5 0.2\n4 5 5 5\n");
  Outcome plain = delmesh(dir, {"mesh", poly, "--json", "--quiet"});
  Outcome extra = delmesh(dir, {"mesh", poly, "--extra", node, "--json", "--quiet", "--check"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  ASSERT_EQ(extra.code, 0) << extra.err;
  EXPECT_EQ(json_value(dir, extra.out, "(d['extra_points'], d['extra_points_used'])"), "(4, 3)");
  // The extra points are vertices (the surface may need more Steiner points near them).
  EXPECT_GE(std::stoul(json_value(dir, extra.out, "d['vertices']")),
            std::stoul(json_value(dir, plain.out, "d['vertices']")) + 3);
  EXPECT_EQ(json_value(dir, extra.out, "d['valid']"), "True");
}

TEST(MeshCommand, SeveralInputFiles) {
  TempDir dir;
  const std::string base = std::string(DELMESH_SHARED_DATA) + "/multi-region-gmsh/sp2tmp01_";
  if (!std::filesystem::exists(base + "1.stl")) GTEST_SKIP() << "shared data not available";
  Outcome r = delmesh(dir, {"mesh", base + "1.stl", base + "2.stl", base + "3.stl", "--check",
                            "--json", "--quiet", "-o", "sp.face"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_value(dir, r.out, "len(d['inputs'])"), "3");
  EXPECT_EQ(json_value(dir, r.out, "len(d['regions'])"), "2");
  EXPECT_EQ(json_value(dir, r.out, "d['valid']"), "True");
  // Each file's surface keeps its own marker (all three files have marker 1).
  std::istringstream face(slurp(dir.file("sp.face")));
  std::size_t faces = 0, has_markers = 0;
  face >> faces >> has_markers;
  std::set<int> markers;
  for (std::size_t i = 0; i < faces; ++i) {
    long idx, a, b, c;
    int marker;
    face >> idx >> a >> b >> c >> marker;
    markers.insert(marker);
  }
  EXPECT_EQ(markers, (std::set<int>{1, 2, 3}));
}

TEST(MeshCommand, UsageAndFileErrors) {
  TempDir dir;
  const std::string poly = dir.write("cubes.poly", two_cubes_poly());
  Outcome r = delmesh(dir, {"mesh", poly, "--frobnicate"});
  EXPECT_EQ(r.code, 109) << r.err;
  r = delmesh(dir, {"mesh"});
  EXPECT_EQ(r.code, 106) << r.err;
  r = delmesh(dir, {"mesh", poly, "--fill", "magic"});
  EXPECT_EQ(r.code, 105) << r.err;
  const std::string missing = dir.file("none.stl");
  r = delmesh(dir, {"mesh", "--quiet", missing});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.rfind("delmesh: error: " + missing + ": cannot open", 0), 0u) << r.err;
  r = delmesh(dir, {"mesh", poly, "-o", "m.xyz"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("m.xyz: unknown mesh format"), std::string::npos) << r.err;
  r = delmesh(dir, {"mesh", "--quiet", poly, "-o", dir.file("no/such/dir/m.vtu")});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("no/such/dir/m.vtu"), std::string::npos) << r.err;
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"cubes.poly"}));
}

/// The first file of a shared-data folder, or "" when it is absent.
std::string first_stl(const std::string& folder) {
  const std::filesystem::path p = std::filesystem::path(DELMESH_SHARED_DATA) / folder;
  if (!std::filesystem::exists(p)) return "";
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(p)) {
    if (e.path().extension() == ".stl") names.insert(e.path().string());
  }
  return names.empty() ? "" : *names.begin();
}

TEST(MeshCommand, OpenSurfaceNamesTheEdge) {
  TempDir dir;
  const std::string stl = first_stl("thingi10k-small/holes");
  if (stl.empty()) GTEST_SKIP() << "shared data not available";
  Outcome r = delmesh(dir, {"mesh", "--quiet", stl, "-o", "x.vtu"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("delmesh: error: " + stl + ": ", 0), 0u) << r.err;
  EXPECT_TRUE(std::regex_search(
      r.err, std::regex(R"(open edge \d+ \(.*\) - \d+ \(.*\) is used only by facet \d+)")))
      << r.err;
  EXPECT_EQ(dir.entries(), std::set<std::string>{});
}

TEST(MeshCommand, SelfIntersectionNamesTwoFacets) {
  TempDir dir;
  const std::string stl = first_stl("thingi10k-small/self_intersecting");
  if (stl.empty()) GTEST_SKIP() << "shared data not available";
  Outcome r = delmesh(dir, {"mesh", "--quiet", stl});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("delmesh: error: " + stl + ": ", 0), 0u) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(R"(facets \d+ and \d+ intersect)"))) << r.err;
}

/// What the README's first command runs (`build/delmesh demo -o out`).
TEST(Demo, WritesTheTransistor) {
  TempDir dir;
  Outcome r = delmesh(dir, {"demo", "--quiet"});  // default directory: out
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  const std::string out = dir.file("out");
  std::set<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    files.insert(e.path().filename().string());
  }
  EXPECT_EQ(files, (std::set<std::string>{"mosfet.vtu", "mosfet.msh"}));
  EXPECT_NE(r.out.find("\n  valid "), std::string::npos);
  EXPECT_NE(r.out.find("yes"), std::string::npos);
  // The per-region summary: "region 1   97 tets, volume 5.55  (substrate)".
  std::map<int, std::size_t> summary;
  const std::regex row(R"(\n  region (\d+) +(\d+) tets, volume [0-9.e+-]+  \(([a-z ]+)\))");
  for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), row);
       it != std::sregex_iterator(); ++it) {
    summary[std::stoi((*it)[1])] = std::stoul((*it)[2]);
  }
  ASSERT_EQ(summary.size(), 5u) << r.out;
  for (int id = 1; id <= 5; ++id) EXPECT_GT(summary[id], 0u) << id;
  const delmesh::TetMesh m = delmesh::io::read_mesh(out + "/mosfet.vtu");
  EXPECT_EQ(tets_per_region(m), summary);
  const delmesh::CheckResult valid = delmesh::check(m, delmesh::CheckLevel::Geometry);
  EXPECT_TRUE(valid.ok()) << valid.message();

  if (!have_meshio()) GTEST_SKIP() << "python3-meshio not installed";
  std::string counts;
  for (const auto& [id, n] : summary) counts += std::to_string(id) + ":" + std::to_string(n) + ",";
  const std::string script =
      "import sys, collections, meshio\n"
      "want = dict(tuple(map(int, kv.split(':'))) for kv in sys.argv[1].strip(',').split(','))\n"
      "m = meshio.read(sys.argv[2])\n"
      "got = collections.Counter(int(r) for r in m.cell_data['region'][0])\n"
      "assert dict(got) == want, (got, want)\n"
      "contacts = set(int(x) for x in m.cell_data['marker'][1])\n"
      "assert {1, 2, 3, 4} <= contacts, contacts\n"
      "g = meshio.read(sys.argv[3])\n"
      "per = collections.Counter()\n"
      "for c, tags in zip(g.cells, g.cell_data['gmsh:physical']):\n"
      "    if c.type == 'tetra': per.update(int(t) for t in tags)\n"
      "assert dict(per) == want, (per, want)\n";
  std::string log;
  EXPECT_EQ(python(dir, script, {counts, out + "/mosfet.vtu", out + "/mosfet.msh"}, &log), 0)
      << log;
  if (!have_gmsh()) GTEST_SKIP() << "gmsh not installed";
  const std::string cmd = "gmsh -check " + quote(out + "/mosfet.msh") + " >/dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST(Demo, JsonAndFrontFill) {
  TempDir dir;
  Outcome insert = delmesh(dir, {"demo", "--quiet", "--json", "-o", ""});
  Outcome front = delmesh(dir, {"demo", "--quiet", "--json", "-o", "", "--fill", "front"});
  ASSERT_EQ(insert.code, 0) << insert.err;
  ASSERT_EQ(front.code, 0) << front.err;
  EXPECT_EQ(dir.entries(), std::set<std::string>{});  // -o "": nothing written
  EXPECT_EQ(json_value(dir, insert.out, "str((d['command'], d['valid'], len(d['regions'])))"),
            "('demo', True, 5)");
  EXPECT_EQ(json_value(dir, insert.out, "[g['name'] for g in d['regions']]"),
            "['substrate', 'source', 'drain', 'gate oxide', 'gate']");
  EXPECT_EQ(json_value(dir, insert.out, "sorted(m['marker'] for m in d['markers'])"),
            "[1, 2, 3, 4, 10, 11, 12, 13, 20, 21, 22, 23]");
  EXPECT_EQ(json_value(dir, insert.out, "abs(d['regions'][3]['volume'] - 0.02) < 1e-12"), "True");
  EXPECT_EQ(json_value(dir, front.out, "d['tets']"), json_value(dir, insert.out, "d['tets']"));
  // The demo refines (q1.414) and improves by default; --radius-edge 0 gives the raw mesh.
  if (json_value(dir, insert.out, "'refine' in d") == "True") {
    EXPECT_EQ(json_value(dir, insert.out, "d['refine']['remaining_bad']"), "0");
    EXPECT_EQ(json_value(dir, insert.out, "d['tets'] > 1000"), "True");
    Outcome raw = delmesh(dir, {"demo", "--quiet", "--json", "-o", "", "--radius-edge", "0"});
    ASSERT_EQ(raw.code, 0) << raw.err;
    EXPECT_EQ(json_value(dir, raw.out, "d['tets'] < 200 and 'refine' not in d"), "True");
  }
  if (json_value(dir, insert.out, "'improvement' in d") == "True") {
    EXPECT_EQ(json_value(dir, insert.out, "d['quality']['min_dihedral'] >= 10"), "True");
  }
}

}  // namespace
