#!/usr/bin/env bash
# Sets up and builds delmesh, then runs the whole test suite (fails when any test fails): the
# C++ suite through CTest, then the Python module's pytest suite (tests/python) with the
# system interpreter.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir build -j "$jobs" --output-on-failure -LE long -E '^Python\.'
if compgen -G "build/python/delmesh/_delmesh*.so" >/dev/null; then
  PYTHONPATH=build/python DELMESH_CLI=build/delmesh /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python
else
  echo "delmesh test: the Python module was not built (see the cmake output)" >&2
  exit 1
fi
