#pragma once
/// \file
/// The expected-outcome manifest of the data tests (tests/data/expected_outcomes.tsv, written by
/// `bench/golden.py outcomes`): for every input of ../shared/data, whether it meshes or which
/// error refuses it. A data test compares what happened with it and fails on anything else, so
/// a file that used to mesh and now fails (or the reverse) is noticed.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "delmesh/surface/plc_check.hpp"

namespace delmesh::test {

struct ExpectedOutcome {
  std::string outcome;  ///< "mesh", "invalid", "surface", "empty"
  std::string detail;   ///< invalid: sorted error kinds, comma-separated; surface: message part
};

/// The manifest, keyed by the path relative to ../shared/data.
inline const std::map<std::string, ExpectedOutcome>& expected_outcomes() {
  static const std::map<std::string, ExpectedOutcome> table = [] {
    std::map<std::string, ExpectedOutcome> t;
    std::ifstream in(std::string(DELMESH_TEST_DATA) + "/expected_outcomes.tsv");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream row(line);
      std::string path;
      ExpectedOutcome e;
      std::getline(row, path, '\t');
      std::getline(row, e.outcome, '\t');
      std::getline(row, e.detail);
      t[path] = e;
    }
    return t;
  }();
  return table;
}

/// The entry of `p` (a file under DELMESH_SHARED_DATA), or nullptr after a test failure when the
/// manifest has none.
inline const ExpectedOutcome* expected_outcome(const std::filesystem::path& p) {
  const std::string key =
      std::filesystem::relative(p, std::filesystem::path(DELMESH_SHARED_DATA)).generic_string();
  const auto& table = expected_outcomes();
  const auto it = table.find(key);
  if (it == table.end()) {
    ADD_FAILURE() << key << ": no entry in tests/data/expected_outcomes.tsv (run "
                  << "bench/golden.py outcomes build/delmesh tests/data/expected_outcomes.tsv)";
    return nullptr;
  }
  return &it->second;
}

/// The error kinds of a report as the manifest writes them.
inline std::string error_kinds(const PlcCheckReport& report) {
  std::set<std::string> kinds;
  for (std::size_t k = 0; k < kNumPlcProblemKinds; ++k) {
    const auto kind = static_cast<PlcProblemKind>(k);
    if (report.counts[k] > 0 && is_error(kind)) kinds.insert(to_string(kind));
  }
  std::string s;
  for (const std::string& k : kinds) s += (s.empty() ? "" : ",") + k;
  return s;
}

}  // namespace delmesh::test
