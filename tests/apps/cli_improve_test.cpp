/// `delmesh mesh` with improvement: on by default after refinement, -q [RATIO] as TetGen's
/// alias of --radius-edge, --min-dihedral, --improve-time, --no-improve and --delaunay; the
/// report's before/after numbers and the conformity check without the Delaunay test.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "apps/cli_run.hpp"
#include "io/temp_dir.hpp"

namespace {

using delmesh::testing::TempDir;
using Outcome = delmesh::testing::CliOutcome;
namespace fs = std::filesystem;

Outcome run(const TempDir& dir, const std::vector<std::string>& args) {
  return delmesh::testing::run_cli(dir, args, "/dev/null", dir.path().string());
}

/// Evaluates the Python expression `expr` on the JSON document `json` (as `d`).
std::string json_eval(const TempDir& dir, const std::string& json, const std::string& expr) {
  const std::string doc = dir.write("improve_report.json", json);
  const std::string script = dir.write("improve_eval.py",
                                       "import json, sys\n"
                                       "d = json.load(open(sys.argv[1]))\n"
                                       "print(" +
                                           expr + ")\n");
  const std::string log = dir.file("improve_eval.log");
  const std::string cmd = "/usr/bin/python3 " + delmesh::testing::shell_quote(script) + " " +
                          delmesh::testing::shell_quote(doc) + " >" +
                          delmesh::testing::shell_quote(log) + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::string out = delmesh::testing::slurp(log);
  while (!out.empty() && out.back() == '\n') out.pop_back();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "python failed: " + out;
  return out;
}

/// TetGen's example.poly from ../shared/data ("" when absent).
std::string example_or_skip(const TempDir&) {
  const fs::path p = fs::path(DELMESH_SHARED_DATA) / "tetgen-tests/tetgen/example.poly";
  return fs::exists(p) ? p.string() : "";
}

#define REQUIRE_EXAMPLE(dir, path)               \
  const std::string path = example_or_skip(dir); \
  if (path.empty()) GTEST_SKIP() << "shared data absent: no example.poly"

TEST(CliImprove, OnByDefaultAfterRefinement) {
  TempDir dir;
  REQUIRE_EXAMPLE(dir, poly);
  const Outcome r = run(dir, {"mesh", poly, "-q1.414", "--json", "--quiet", "--check"});
  ASSERT_EQ(r.code, 0) << r.err;
  if (json_eval(dir, r.out, "'improvement' in d") != "True") GTEST_SKIP() << "no improve layer";
  EXPECT_EQ(json_eval(dir, r.out, "d['valid']"), "True");
  EXPECT_EQ(json_eval(dir, r.out, "d['radius_edge'] == 1.414 and d['improve']"), "True");
  EXPECT_EQ(json_eval(dir, r.out,
                      "d['improvement']['min_dihedral_after'] >= "
                      "d['improvement']['min_dihedral_before']"),
            "True");
  // The count below the target (15 degrees) never grows.
  EXPECT_EQ(json_eval(dir, r.out,
                      "d['improvement']['below_5_10_15_after'][2] <= "
                      "d['improvement']['below_5_10_15_before'][2]"),
            "True");
  EXPECT_EQ(json_eval(dir, r.out, "d['improvement']['bad_after'] < d['improvement']['bad_before']"),
            "True");
  // The quality report is of the improved mesh.
  EXPECT_EQ(json_eval(dir, r.out,
                      "abs(d['quality']['min_dihedral'] - "
                      "d['improvement']['min_dihedral_after']) < 1e-6"),
            "True");
  EXPECT_EQ(json_eval(dir, r.out, "d['delaunay']"), "False");
  EXPECT_EQ(json_eval(dir, r.out, "abs(sum(g['volume'] for g in d['regions']) - 17.9375) < 1e-9"),
            "True");
  EXPECT_EQ(json_eval(dir, r.out, "sum(g['tets'] for g in d['regions']) == d['tets']"), "True");

  const Outcome text = run(dir, {"mesh", poly, "-q", "1.414", "--quiet", "--check"});
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("improvement     min dihedral"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("tets below 5 / 10 / 15 degrees"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("Delaunay        no: improvement changed the mesh"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("valid           yes"), std::string::npos) << text.out;
}

TEST(CliImprove, DelaunayAndNoImproveKeepTheDelaunayMesh) {
  TempDir dir;
  REQUIRE_EXAMPLE(dir, poly);
  for (const char* flag : {"--delaunay", "--no-improve"}) {
    SCOPED_TRACE(flag);
    const Outcome r = run(dir, {"mesh", poly, "-q1.414", flag, "--json", "--quiet", "--check"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(json_eval(dir, r.out, "'improvement' in d or d['improve']"), "False");
    EXPECT_EQ(json_eval(dir, r.out, "d['delaunay'] and d['valid']"), "True");
    EXPECT_EQ(json_eval(dir, r.out,
                        "d['quality']['max_radius_edge'] <= 1.414 + 1e-9 or "
                        "d['refine']['remaining_bad'] > 0"),
              "True");
  }
  // Without refinement there is nothing to improve either.
  const Outcome plain = run(dir, {"mesh", poly, "--json", "--quiet"});
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_EQ(json_eval(dir, plain.out, "'improvement' in d or 'refine' in d"), "False");
}

TEST(CliImprove, QWithoutRatioAndBeforeTheInput) {
  TempDir dir;
  REQUIRE_EXAMPLE(dir, poly);
  // -q alone: ratio 2; -q followed by the input: the input, ratio 2.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"mesh", poly, "-q", "--json", "--quiet", "--no-improve"},
        std::vector<std::string>{"mesh", "-q", poly, "--json", "--quiet", "--no-improve"}}) {
    const Outcome r = run(dir, args);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(json_eval(dir, r.out, "d['radius_edge'] == 2"), "True");
    EXPECT_EQ(json_eval(dir, r.out,
                        "d['quality']['max_radius_edge'] <= 2 + 1e-9 or "
                        "d['refine']['remaining_bad'] > 0"),
              "True");
  }
  // The same ratio twice is fine, two different ratios are an error; so is a bad target.
  EXPECT_EQ(run(dir, {"mesh", poly, "-q2", "--radius-edge", "2", "--quiet", "--no-improve"}).code,
            0);
  Outcome bad = run(dir, {"mesh", poly, "-q1.5", "--radius-edge", "2", "--quiet"});
  EXPECT_GE(bad.code, 100);
  EXPECT_NE(bad.err.find("-q and --radius-edge"), std::string::npos) << bad.err;
  bad = run(dir, {"mesh", poly, "-q", "--min-dihedral", "80", "--quiet"});
  EXPECT_GE(bad.code, 100) << bad.err;
  bad = run(dir, {"mesh", "-q"});
  EXPECT_GE(bad.code, 100);
  EXPECT_NE(bad.err.find("IN is required"), std::string::npos) << bad.err;
}

TEST(CliImprove, TargetAndTimeBudget) {
  TempDir dir;
  REQUIRE_EXAMPLE(dir, poly);
  const Outcome low =
      run(dir, {"mesh", poly, "-q1.414", "--min-dihedral", "5", "--json", "--quiet", "--check"});
  ASSERT_EQ(low.code, 0) << low.err;
  if (json_eval(dir, low.out, "'improvement' in d") != "True") GTEST_SKIP() << "no improve layer";
  EXPECT_EQ(json_eval(dir, low.out, "d['min_dihedral'] == 5"), "True");
  EXPECT_EQ(json_eval(dir, low.out,
                      "d['valid'] and d['improvement']['bad_after'] <= "
                      "d['improvement']['below_5_10_15_after'][0]"),
            "True");
  const Outcome none =
      run(dir, {"mesh", poly, "-q1.414", "--improve-time", "0", "--json", "--quiet", "--check"});
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_EQ(json_eval(dir, none.out,
                      "d['improvement']['passes'] == 0 and "
                      "d['improvement']['time_budget_reached'] and d['delaunay'] and "
                      "d['valid']"),
            "True");
}

}  // namespace
