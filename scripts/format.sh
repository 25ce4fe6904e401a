#!/usr/bin/env bash
# Formats every C++ file git tracks as .clang-format says; with --check, changes nothing and
# fails when a file is not formatted (CI runs it so).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v clang-format >/dev/null; then
  if [ "$(id -u)" -eq 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q clang-format >/dev/null
  else
    echo "delmesh format: clang-format is missing (apt-get install clang-format)" >&2
    exit 1
  fi
fi
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if [ "${1:-}" = "--check" ]; then
  clang-format --dry-run --Werror "${files[@]}"
else
  clang-format -i "${files[@]}"
fi
