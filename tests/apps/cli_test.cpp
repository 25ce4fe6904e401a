/// The delmesh program, run as a user runs it: exit codes, the one-line error messages, the
/// files written (and no temporary files left), the JSON output.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_run.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/io/points.hpp"
#include "io/temp_dir.hpp"

namespace {

using delmesh::testing::TempDir;

using Outcome = delmesh::testing::CliOutcome;
using delmesh::testing::shell_quote;
using delmesh::testing::slurp;

/// Runs `delmesh args...` with stdout and stderr captured.
Outcome delmesh(const TempDir& dir, const std::vector<std::string>& args,
                const std::string& stdin_file = "/dev/null") {
  return delmesh::testing::run_cli(dir, args, stdin_file);
}

bool have_python() {
  return std::system("/usr/bin/python3 -c pass >/dev/null 2>&1") == 0;
}

/// Runs a python3 script on `input` as stdin; its exit code.
int python(const TempDir& dir, const std::string& script, const std::string& input) {
  std::string s = dir.write("script.py", script);
  std::string in = dir.write("stdin.txt", input);
  std::string cmd = "/usr/bin/python3 ";
  cmd.append(shell_quote(s)).append(" <").append(shell_quote(in));
  int status = std::system(cmd.c_str());
  std::remove(s.c_str());
  std::remove(in.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The 8 corners of the unit cube and a jittered interior grid: a valid, non-degenerate input.
std::string cube_node(int grid = 4) {
  std::vector<double> xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0,
                             0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      for (int k = 0; k < grid; ++k) {
        double p[3] = {(i + 0.5) / grid + 0.013 * ((j * 7 + k * 3) % 5 - 2) / grid,
                       (j + 0.5) / grid + 0.011 * ((k * 5 + i * 2) % 7 - 3) / grid,
                       (k + 0.5) / grid + 0.017 * ((i * 3 + j) % 3 - 1) / grid};
        xyz.insert(xyz.end(), p, p + 3);
      }
    }
  }
  std::string s = std::to_string(xyz.size() / 3) + " 3 0 0\n";
  for (std::size_t v = 0; v < xyz.size() / 3; ++v) {
    char line[128];
    std::snprintf(line, sizeof line, "%zu %.17g %.17g %.17g\n", v + 1, xyz[3 * v], xyz[3 * v + 1],
                  xyz[3 * v + 2]);
    s += line;
  }
  return s;
}

/// The value printed after `label` in the text output ("  tetrahedra   123").
std::string field(const std::string& out, const std::string& label) {
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::size_t p = line.find_first_not_of(' ');
    if (p == std::string::npos || line.compare(p, label.size(), label) != 0) continue;
    std::size_t v = line.find_first_not_of(' ', p + label.size());
    if (v != std::string::npos && v > p + label.size()) return line.substr(v);
  }
  return "";
}

TEST(Cli, VersionAndHelp) {
  TempDir dir;
  Outcome r = delmesh(dir, {"--version"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("delmesh ", 0), 0u) << r.out;
  r = delmesh(dir, {"--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* sub : {"delaunay", "demo", "quality"}) {
    EXPECT_NE(r.out.find(sub), std::string::npos) << r.out;
  }
  r = delmesh(dir, {"delaunay", "--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--algorithm"), std::string::npos) << r.out;
}

TEST(Cli, UsageErrorsUseCli11Codes) {
  TempDir dir;
  std::string pts = dir.write("p.node", cube_node(1));
  Outcome r = delmesh(dir, {"delaunay", pts, "--bogus"});
  EXPECT_GE(r.code, 100) << r.err;
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  r = delmesh(dir, {});
  EXPECT_GE(r.code, 100) << r.err;
  r = delmesh(dir, {"delaunay"});
  EXPECT_GE(r.code, 100) << r.err;
  EXPECT_NE(r.err.find("POINTS"), std::string::npos) << r.err;
  r = delmesh(dir, {"delaunay", pts, "--algorithm", "magic"});
  EXPECT_GE(r.code, 100) << r.err;
  r = delmesh(dir, {"frobnicate"});
  EXPECT_GE(r.code, 100) << r.err;
  EXPECT_NE(r.err.find("not expected: frobnicate"), std::string::npos) << r.err;
  r = delmesh(dir, {});
  EXPECT_NE(r.err.find("is required"), std::string::npos) << r.err;
}

TEST(Cli, MissingFile) {
  TempDir dir;
  const std::string missing = dir.file("nope.node");
  Outcome r = delmesh(dir, {"delaunay", missing});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "delmesh: error: " + missing + ": cannot open: No such file or directory\n");
  EXPECT_EQ(r.out, "");
  r = delmesh(dir, {"quality", dir.file("nope.vtu")});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.rfind("delmesh: error: " + dir.file("nope.vtu") + ": cannot open", 0), 0u);
}

TEST(Cli, MalformedFileOfEachFormat) {
  TempDir dir;
  struct Case {
    const char* name;
    std::string content;
    const char* message;  // after "delmesh: error: <path>:"
  };
  std::string ply_binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\n"
      "property double y\nproperty double z\nend_header\n" +
      std::string(40, '\0');
  const Case cases[] = {
      {"a.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1\n4 0 0 1\n",
       "4: expected 4 numbers (index x y z), got 3"},
      {"b.node", "4 2 0 0\n", "1: expected dimension 3, got 2"},
      {"c.xyz", "0 0 0\n1 0 0\n0 1 zero\n0 0 1\n", "3: expected a coordinate, got 'zero'"},
      {"d.csv", "x,y,z\n0,0,0\n1,0\n", "3: expected 3 numbers (x y z), got 2"},
      {"e.txt", "3\n5\n0 0 0\n1 0 0\n", "4: qhull format: expected 5 points, file ends after 2"},
      {"f.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nend_header\n",
       "3: vertex element has no property 'y'"},
      {"g.ply",
       "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n0 0 0\n0 1\n",
       "9: expected more values for vertex 1"},
      {"h.ply", ply_binary, " unexpected end of file in vertex 1"},
      {"i.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 nan\n", "4: coordinate nan is not a finite number"},
      {"j.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1e200\n",
       "4: coordinate 1e200 is outside the supported range"},
      {"k.obj", "v 0 0 0\n", " unknown point format '.obj'"},
  };
  for (const Case& c : cases) {
    std::string p = dir.write(c.name, c.content);
    Outcome r = delmesh(dir, {"delaunay", p});
    EXPECT_EQ(r.code, 1) << c.name << ": " << r.err;
    const std::string expected = "delmesh: error: " + p + ":" + c.message;
    EXPECT_EQ(r.err.rfind(expected, 0), 0u) << "expected: " << expected << "\ngot: " << r.err;
    // One line.
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
}

TEST(Cli, TooFewPointsAndCoplanar) {
  TempDir dir;
  std::string three = dir.write("three.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  Outcome r = delmesh(dir, {"delaunay", three});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "delmesh: error: " + three + ": 3 points; a tetrahedralization needs at least 4\n");

  std::string flat = dir.write("flat.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.25 0\n");
  r = delmesh(dir, {"delaunay", flat});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_EQ(r.err.rfind("delmesh: error: " + flat + ": ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;

  std::string dup = dir.write("dup.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 0\n1 0 0\n");
  r = delmesh(dir, {"delaunay", dup});
  EXPECT_EQ(r.code, 2) << r.out << r.err;
}

TEST(Cli, WritesVtuAndTetgenWithoutTemporaries) {
  TempDir dir;
  std::string pts = dir.write("cube.node", cube_node());
  Outcome r = delmesh(dir, {"delaunay", pts, "-o", dir.file("m.vtu"), "--check"});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(field(r.out, "points"), "72");
  EXPECT_EQ(field(r.out, "duplicates"), "0");
  EXPECT_EQ(field(r.out, "valid"), "yes");
  for (const char* phase : {"read", "sort", "insert", "write", "total", "peak memory"}) {
    EXPECT_NE(field(r.out, phase), "") << phase << " missing in\n" << r.out;
  }
  const std::size_t tets = std::stoul(field(r.out, "tetrahedra"));
  EXPECT_GT(tets, 0u);
  delmesh::TetMesh m = delmesh::io::read_mesh(dir.file("m.vtu"));
  EXPECT_EQ(m.coords, delmesh::io::read_points(pts));
  EXPECT_EQ(m.num_real_tets(), tets);

  r = delmesh(dir, {"delaunay", pts, "-o", dir.file("m.ele")});
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"cube.node", "m.vtu", "m.node", "m.ele"}));
  EXPECT_EQ(delmesh::io::read_mesh(dir.file("m.node")).num_real_tets(), tets);

  // Without -o nothing is written.
  r = delmesh(dir, {"delaunay", pts});
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(field(r.out, "write"), "");
  EXPECT_EQ(dir.entries().size(), 4u);

  // Conversion back and forth keeps the mesh.
  r = delmesh(dir, {"convert", dir.file("m.vtu"), dir.file("c.ele")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(delmesh::io::read_mesh(dir.file("c.ele")).tet_vertices,
            delmesh::io::read_mesh(dir.file("m.vtu")).tet_vertices);
  std::remove(dir.file("c.node").c_str());
  std::remove(dir.file("c.ele").c_str());

  // The quality report of the written mesh.
  r = delmesh(dir, {"quality", dir.file("m.vtu")});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(tets)), std::string::npos) << r.out;
}

TEST(Cli, OutputErrors) {
  TempDir dir;
  std::string pts = dir.write("cube.node", cube_node(1));
  Outcome r = delmesh(dir, {"delaunay", pts, "-o", dir.file("m.stl")});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "delmesh: error: " + dir.file("m.stl") +
                       ": unknown mesh format; expected .node, .ele, .face, .vtu, .msh or .mesh\n");
  const std::string deep = dir.file("no/such/dir/m.vtu");
  r = delmesh(dir, {"delaunay", pts, "-o", deep});
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "delmesh: error: " + deep + ": cannot create: No such file or directory\n");
  EXPECT_EQ(dir.entries(), (std::set<std::string>{"cube.node"}));
}

TEST(Cli, JsonOutputParses) {
  if (!have_python()) GTEST_SKIP() << "/usr/bin/python3 not available to parse the JSON";
  TempDir dir;
  std::string pts =
      dir.write("cube.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n0.3 0.3 0.3\n0 0 0\n");
  Outcome r = delmesh(dir, {"delaunay", pts, "--json", "--check", "-o", dir.file("o.vtu")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  const std::string script =
      "import json, sys\n"
      "d = json.load(sys.stdin)\n"
      "assert d['command'] == 'delaunay', d\n"
      "assert d['points'] == 7 and d['duplicates'] == 1, d\n"
      "assert d['tets'] > 0 and d['hull_faces'] > 0, d\n"
      "for k in ('read', 'sort', 'insert', 'write', 'total'): assert k in d['seconds'], d\n"
      "assert d['peak_rss_bytes'] > 0, d\n"
      "assert d['valid'] is True, d\n"
      "assert len(d['outputs']) == 1 and d['outputs'][0].endswith('o.vtu'), d\n";
  EXPECT_EQ(python(dir, script, r.out), 0) << r.out;
}

TEST(Cli, AlgorithmFront) {
  TempDir dir;
  std::string pts = dir.write("cube.node", cube_node());
  Outcome insert = delmesh(dir, {"delaunay", pts});
  ASSERT_EQ(insert.code, 0) << insert.err;
  Outcome help = delmesh(dir, {"delaunay", "--help"});
  Outcome front = delmesh(dir, {"delaunay", pts, "--algorithm", "front", "--check"});
  ASSERT_EQ(front.code, 0) << front.out << front.err;
  EXPECT_EQ(field(front.out, "tetrahedra"), field(insert.out, "tetrahedra"));
  EXPECT_EQ(field(front.out, "hull faces"), field(insert.out, "hull faces"));
  EXPECT_EQ(field(front.out, "valid"), "yes");
}

/// TetGen as an independent oracle: for random points (general position) the Delaunay
/// tetrahedralization is unique, so delmesh's tets must be TetGen's, as vertex sets.
TEST(Cli, SameTetsAsTetgen) {
  if (std::system("command -v tetgen >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "tetgen not installed (Debian package tetgen)";
  }
  TempDir dir;
  std::uint64_t state = 99;
  auto uniform = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1p-53;
  };
  const int n = 3000;
  std::string node = std::to_string(n) + " 3 0 0\n";
  for (int i = 0; i < n; ++i) {
    char line[128];
    std::snprintf(line, sizeof line, "%d %.17g %.17g %.17g\n", i + 1, uniform(), uniform(),
                  uniform());
    node += line;
  }
  const std::string pts = dir.write("pts.node", node);
  std::string cmd = "cd ";
  cmd.append(shell_quote(dir.path().string())).append(" && tetgen -Q pts.node >/dev/null 2>&1");
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  Outcome r = delmesh(dir, {"delaunay", pts, "-o", dir.file("d.ele")});
  ASSERT_EQ(r.code, 0) << r.err;
  auto canonical = [](const delmesh::TetMesh& m) {
    std::vector<std::array<delmesh::VertexId, 4>> tets;
    for (delmesh::TetId t = 0; t < m.num_tet_slots(); ++t) {
      std::array<delmesh::VertexId, 4> v = {m.vertex(t, 0), m.vertex(t, 1), m.vertex(t, 2),
                                            m.vertex(t, 3)};
      std::sort(v.begin(), v.end());
      tets.push_back(v);
    }
    std::sort(tets.begin(), tets.end());
    return tets;
  };
  const auto ours = canonical(delmesh::io::read_mesh(dir.file("d.ele")));
  const auto theirs = canonical(delmesh::io::read_mesh(dir.file("pts.1.ele")));
  EXPECT_EQ(ours.size(), theirs.size());
  EXPECT_TRUE(ours == theirs);
}

}  // namespace
