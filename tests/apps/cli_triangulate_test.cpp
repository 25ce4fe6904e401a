// `delmesh triangulate`: switches, outputs read back, the demo, errors and exit codes.

#include <gtest/gtest.h>

#include <filesystem>

#include "apps/cli_run.hpp"
#include "io/temp_dir.hpp"

namespace delmesh::testing {
namespace {

const char* const kSquare =
    "4 2 0 1\n1 0 0 1\n2 1 0 1\n3 1 1 1\n4 0 1 1\n"
    "4 1\n1 1 2 7\n2 2 3 7\n3 3 4 8\n4 4 1 8\n0\n";

TEST(CliTriangulate, WritesEveryFormat) {
  TempDir dir;
  const std::string in = dir.write("sq.poly", kSquare);
  const CliOutcome r =
      run_cli(dir, {"triangulate", in, "-q30", "-a", "0.01", "--check", "-o", dir.file("out.node"),
                    "-o", dir.file("out.vtu"), "-o", dir.file("out.msh"), "-o", dir.file("out.svg"),
                    "--quality-svg", dir.file("q.svg")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("check            valid"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 triangles below it"), std::string::npos) << r.out;
  for (const char* f :
       {"out.node", "out.ele", "out.poly", "out.edge", "out.vtu", "out.msh", "out.svg", "q.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file(f))) << f;
  }
  EXPECT_NE(slurp(dir.file("out.msh")).find("\"marker_7\""), std::string::npos);
  EXPECT_NE(slurp(dir.file("out.svg")).find("<svg"), std::string::npos);
  // The written .node/.poly pair reads back as input (the .poly names its vertices in .node).
  const CliOutcome again = run_cli(dir, {"triangulate", dir.file("out.poly"), "--check", "--json"});
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("\"valid\":true"), std::string::npos) << again.out;
}

TEST(CliTriangulate, QWithoutValueAndNodeInput) {
  TempDir dir;
  const std::string in = dir.write("pts.node", "5 2 0 0\n0 0 0\n1 1 0\n2 1 1\n3 0 1\n4 0.5 0.3\n");
  const CliOutcome r = run_cli(dir, {"triangulate", "-q", in, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"min_angle_bound\":20.7"), std::string::npos) << r.out;
}

TEST(CliTriangulate, Demo) {
  TempDir dir;
  const CliOutcome r = run_cli(dir, {"triangulate", "--demo", "--check", "-o", dir.file("mos.msh"),
                                     "-o", dir.file("mos.svg")});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("bound            30.000 degrees: 0 triangles below it"), std::string::npos)
      << r.out;
  const std::string msh = slurp(dir.file("mos.msh"));
  for (const char* g :
       {"\"marker_2\"", "\"marker_3\"", "\"marker_4\"", "\"marker_5\"", "\"region_4\""}) {
    EXPECT_NE(msh.find(g), std::string::npos) << g;
  }
}

TEST(CliTriangulate, Errors) {
  TempDir dir;
  EXPECT_EQ(run_cli(dir, {"triangulate", dir.file("missing.poly")}).code, 1);
  const std::string bad = dir.write("bad.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 x 1\n");
  const CliOutcome r = run_cli(dir, {"triangulate", bad});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("bad.poly:4:"), std::string::npos) << r.err;
  const std::string line = dir.write("line.node", "3 2 0 0\n1 0 0\n2 1 1\n3 2 2\n");
  EXPECT_EQ(run_cli(dir, {"triangulate", line}).code, 2);
}

}  // namespace
}  // namespace delmesh::testing
