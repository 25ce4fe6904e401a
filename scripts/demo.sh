#!/usr/bin/env bash
# Sets up and builds delmesh, then runs the built-in example.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build/delmesh demo -o out
