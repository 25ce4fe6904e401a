#pragma once
/// \file
/// generate() over the expected-outcome manifest (tests/common/expected_outcomes.hpp): the
/// small inputs in the default suite (data_test.cpp), the big ones as a long test.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "common/expected_outcomes.hpp"
#include "delmesh/delmesh.hpp"

namespace delmesh::test {

inline bool is_big(const std::string& key) {
  for (const char* big :
       {"cgal/am.off", "cgal/u_arch.off", "meshlab/casting.off", "meshlab/knot_max_simplified.stl",
        "meshlab/ascii-screwdriver.ply", "stanfordbunny.smesh"})
    if (key.find(big) != std::string::npos) return true;
  return false;
}

/// Every input of ../shared/data: the manifest's outcome; the ones that mesh are refined to
/// -q1.414 (and improved) and pass the conformity check.
inline void run_manifest(bool big) {
  if (!std::filesystem::exists(DELMESH_SHARED_DATA)) GTEST_SKIP() << "shared data absent";
  std::size_t meshed = 0, refused = 0;
  for (const auto& [key, want] : expected_outcomes()) {
    if (is_big(key) != big) continue;
    const std::filesystem::path p = std::filesystem::path(DELMESH_SHARED_DATA) / key;
    if (!std::filesystem::exists(p)) {
      ADD_FAILURE() << key << " is in the manifest but not in ../shared/data";
      continue;
    }
    SCOPED_TRACE(key);
    const Plc plc = io::read_plc(p.string());
    GenerateOptions o;
    o.radius_edge = 1.414;
    o.check = true;
    try {
      const Mesh m = generate(plc, o);
      EXPECT_EQ(want.outcome, "mesh") << "meshed, expected " << want.outcome << " " << want.detail;
      EXPECT_EQ(want.detail, std::to_string(m.regions().size()) + " regions");
      EXPECT_TRUE(m.report().valid()) << m.report().verdict.message();
      ++meshed;
    } catch (const Error& e) {
      ++refused;
      const std::string what = e.what();
      switch (e.kind()) {
        case ErrorKind::InvalidInput:
          EXPECT_EQ(want.outcome, "invalid") << what;
          ASSERT_NE(e.input_report(), nullptr) << what;
          EXPECT_EQ(error_kinds(*e.input_report()), want.detail) << what;
          break;
        case ErrorKind::Surface:
          EXPECT_EQ(want.outcome, "surface") << what;
          EXPECT_NE(what.find(want.detail), std::string::npos) << what;
          break;
        case ErrorKind::Empty:
          EXPECT_EQ(want.outcome, "empty") << what;
          break;
        default:
          ADD_FAILURE() << "unexpected error kind " << to_string(e.kind()) << ": " << what;
      }
    }
  }
  std::printf("manifest: %zu meshed at -q1.414 and checked, %zu refused as expected\n", meshed,
              refused);
}

}  // namespace delmesh::test
