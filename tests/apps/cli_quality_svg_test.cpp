/// `delmesh quality MESH --svg FILE`: the picture is written whole (no temporary left behind),
/// parses as XML, and has one bar per non-empty histogram bin of the report.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli_run.hpp"
#include "delmesh/geom/measures.hpp"
#include "delmesh/io/mesh_io.hpp"
#include "delmesh/mesh/check.hpp"
#include "delmesh/mesh/quality.hpp"
#include "io/temp_dir.hpp"

namespace {

using namespace delmesh;
using delmesh::testing::TempDir;

std::string quote(const std::string& s) {
  return delmesh::testing::shell_quote(s);
}
using delmesh::testing::slurp;

/// Exit code of a shell command.
int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool have_python() {
  return run("/usr/bin/python3 -c pass >/dev/null 2>&1") == 0;
}

VertexId add_point(TetMesh& m, double x, double y, double z) {
  const double p[3] = {x, y, z};
  return m.add_vertex(p);
}

void add_positive_tet(TetMesh& m, VertexId a, VertexId b, VertexId c, VertexId d) {
  if (geom::tet_signed_volume(m.point(a), m.point(b), m.point(c), m.point(d)) < 0) std::swap(c, d);
  m.new_tet(a, b, c, d);
}

/// Disjoint tets of several shapes: wedges with smallest angle `deg` (at the edge along x),
/// Kuhn cubes, a regular tet, so both histograms have several non-empty and empty bins.
TetMesh sample_mesh() {
  TetMesh m;
  double x = 0;
  for (double deg : {3.0, 8.0, 8.5, 22.0, 33.0, 33.5, 33.7}) {
    const double t = deg * M_PI / 180;
    const VertexId o = add_point(m, x, 0, 0), a = add_point(m, x + 1, 0, 0),
                   b = add_point(m, x, 1, 0), d = add_point(m, x, std::cos(t), std::sin(t));
    add_positive_tet(m, o, a, b, d);
    x += 3;
  }
  for (int c = 0; c < 3; ++c) {
    const VertexId base = static_cast<VertexId>(m.num_vertices());
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) add_point(m, x + i, j, k);
    const int orders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    const VertexId step[3] = {1, 2, 4};
    for (const auto& o : orders) {
      const VertexId v1 = base + step[o[0]], v2 = v1 + step[o[1]], v3 = v2 + step[o[2]];
      add_positive_tet(m, base, v1, v2, v3);
    }
    x += 3;
  }
  const VertexId p = add_point(m, x + 1, 1, 1), q = add_point(m, x + 1, -1, -1),
                 r = add_point(m, x - 1, 1, -1), s = add_point(m, x - 1, -1, 1);
  add_positive_tet(m, p, q, r, s);
  return m;
}

std::size_t non_empty(const auto& histogram) {
  std::size_t n = 0;
  for (auto c : histogram) n += c > 0;
  return n;
}

TEST(CliQualitySvg, OneBarPerNonEmptyBinAndWellFormed) {
  if (!have_python()) GTEST_SKIP() << "/usr/bin/python3 not available";
  TempDir dir;
  const TetMesh mesh = sample_mesh();
  const CheckResult ok = check(mesh, CheckLevel::Geometry);
  ASSERT_TRUE(ok.ok()) << ok.message();
  // A name with XML specials: the title must be escaped.
  const std::string base = dir.file("a&b<c>");
  io::write_tetgen(mesh, base);
  const std::string svg = dir.file("q.svg");
  ASSERT_EQ(run(quote(DELMESH_BINARY) + " quality " + quote(base + ".ele") + " --svg " +
                quote(svg) + " >/dev/null 2>&1"),
            0);
  // Exactly the picture in the directory besides the mesh: no temporary left.
  for (const auto& name : dir.entries())
    EXPECT_TRUE(name == "q.svg" || name.rfind("a&b<c>.", 0) == 0) << name;

  // Well-formed XML, and the bars counted by the XML parser.
  const std::string count_file = dir.file("bars.txt");
  ASSERT_EQ(run("/usr/bin/python3 -c " +
                quote("import xml.dom.minidom, sys; xml.dom.minidom.parse(sys.argv[1])") + " " +
                quote(svg)),
            0);
  ASSERT_EQ(run("/usr/bin/python3 -c " +
                quote("import xml.dom.minidom, sys\n"
                      "d = xml.dom.minidom.parse(sys.argv[1])\n"
                      "bars = [r for r in d.getElementsByTagName('rect')"
                      " if r.getAttribute('class') == 'bar']\n"
                      "assert all(float(r.getAttribute('height')) > 0 for r in bars)\n"
                      "print(len(bars))\n"
                      "print(d.getElementsByTagName('title')[0].firstChild.data)\n") +
                " " + quote(svg) + " >" + quote(count_file)),
            0);
  std::istringstream counted(slurp(count_file));
  std::size_t bars = 0;
  std::string title;
  counted >> bars;
  counted >> title;

  const QualityReport r = quality_report(io::read_mesh(base + ".ele"));
  ASSERT_EQ(r.num_tets, mesh.num_real_tets());
  const std::size_t expected =
      non_empty(r.min_dihedral_histogram) + non_empty(r.radius_edge_histogram);
  EXPECT_GE(non_empty(r.min_dihedral_histogram), 5u);  // the sample spreads over several bins
  EXPECT_GE(non_empty(r.radius_edge_histogram), 3u);
  EXPECT_EQ(bars, expected);
  EXPECT_EQ(title, "a&b<c>.ele");
  // Each non-empty bin's count is written in the picture.
  const std::string text = slurp(svg);
  EXPECT_NE(text.find(">18</text>"), std::string::npos);  // the 18 Kuhn tets at 45 degrees
  EXPECT_EQ(text.find("http://", text.find("xmlns") + 40), std::string::npos)
      << "no external references";
}

TEST(CliQualitySvg, UnwritableDestinationFailsAndLeavesNothing) {
  TempDir dir;
  const TetMesh mesh = sample_mesh();
  const CheckResult ok = check(mesh, CheckLevel::Geometry);
  ASSERT_TRUE(ok.ok()) << ok.message();
  io::write_tetgen(mesh, dir.file("m"));
  const std::string svg = dir.file("no-such-dir/q.svg");
  EXPECT_EQ(run(quote(DELMESH_BINARY) + " quality " + quote(dir.file("m.ele")) + " --svg " +
                quote(svg) + " >/dev/null 2>&1"),
            3);  // kExitWriteError
  for (const auto& name : dir.entries()) EXPECT_EQ(name.rfind("m.", 0), 0u) << name;
}

}  // namespace
