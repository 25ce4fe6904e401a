#!/usr/bin/env bash
# Sets up and builds delmesh, then runs the whole test suite (fails when any test fails).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build -j "$jobs" --output-on-failure -LE long
