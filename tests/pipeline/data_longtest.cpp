/// The big inputs of ../shared/data through generate() at -q1.414 with the conformity check,
/// against the expected-outcome manifest (a long test: seconds each).

#include <gtest/gtest.h>

#include "pipeline/manifest_run.hpp"

TEST(GenerateDataLong, BigInputsHaveTheirExpectedOutcome) {
  delmesh::test::run_manifest(true);
}
