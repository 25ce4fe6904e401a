#pragma once
/// \file
/// Helper of the volume data tests: mesh one file and compare the outcome with the manifest
/// (tests/common/expected_outcomes.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/expected_outcomes.hpp"
#include "delmesh/io/read_plc.hpp"
#include "volume/volume_test_util.hpp"

namespace delmesh::test {

/// Reads `p` and meshes it with both fills (mesh_both). The outcome must be the manifest's:
/// a mesh, or a MeshError of the expected kind (invalid input: with exactly the expected error
/// kinds in its report; a failed surface: with the expected words in its message). Prints one
/// line.
inline void mesh_file(const std::filesystem::path& p) {
  SCOPED_TRACE(p.string());
  const ExpectedOutcome* want = expected_outcome(p);
  if (want == nullptr) return;
  const Plc plc = io::read_plc(p.string());
  const auto t0 = std::chrono::steady_clock::now();
  MeshResult r;
  try {
    r = mesh_both(plc, p.filename().string());
  } catch (const MeshError& e) {
    const std::string what = e.what();
    std::string line = what.substr(0, 160);
    std::replace(line.begin(), line.end(), '\n', ' ');
    EXPECT_FALSE(what.empty());
    if (e.kind() == MeshError::Kind::InvalidInput) {
      EXPECT_EQ(want->outcome, "invalid") << what;
      EXPECT_EQ(error_kinds(e.report()), want->detail) << what;
    } else if (e.kind() == MeshError::Kind::Surface) {
      EXPECT_EQ(want->outcome, "surface") << what;
      EXPECT_NE(what.find(want->detail), std::string::npos) << what;
    } else {
      EXPECT_EQ(want->outcome, "empty") << "unexpected kind " << int(e.kind()) << ": " << what;
    }
    std::printf("%-40s MeshError %d: %s\n", p.filename().c_str(), int(e.kind()), line.c_str());
    std::fflush(stdout);
    return;
  }
  EXPECT_EQ(want->outcome, "mesh") << "expected " << want->outcome << " " << want->detail;
  EXPECT_EQ(want->detail, std::to_string(r.regions.size()) + " regions");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& st = r.stats;
  std::printf(
      "%-40s %zu regions %zu vertices %zu tets; insert: check %.3f surface %.3f classify "
      "%.3f fill %.3f total %.3f s; both fills + checks %.2f s\n",
      p.filename().c_str(), r.regions.size(), st.vertices, st.tets, st.check_seconds,
      st.surface_seconds, st.classify_seconds, st.fill_seconds, st.total_seconds, s);
  std::fflush(stdout);
}

}  // namespace delmesh::test
