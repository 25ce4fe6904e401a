#!/usr/bin/env bash
# Builds the reader fuzzers (clang, libFuzzer + AddressSanitizer) in build-fuzz and runs each for
# a bounded time, seeded from ../shared/data and tests/data by file extension.
#   bench/fuzz/run.sh [SECONDS_PER_READER] [READER...]
# Findings (crash-*, timeout-*, leak-*, oom-*) land in build-fuzz/artifacts/<reader>/; turn each
# into a regression input in tests/data/fuzz/ with a test in tests/io/reader_fuzz_regression_test.cpp.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-60}
shift || true
readers=("$@")
if [ ${#readers[@]} -eq 0 ]; then
  readers=(off obj stl ply ply_points poly smesh medit_plc node_points xyz mtr ele vtu msh medit_mesh)
fi
build=$root/build-fuzz
# FUZZ_NO_BUILD=1 runs the harnesses already built (e.g. a second run.sh in parallel).
if [ -z "${FUZZ_NO_BUILD:-}" ]; then
  CXX=${CXX:-clang++} cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDELMESH_FUZZ=ON \
    -DDELMESH_BUILD_TESTS=OFF -DDELMESH_BUILD_BENCH=OFF -DDELMESH_WERROR=OFF -DDELMESH_NATIVE=OFF >/dev/null
  cmake --build "$build" -j2 --target $(printf 'fuzz_%s ' "${readers[@]}") >/dev/null
fi

# Seeds for the mesh formats, which the data folders do not hold: a small mesh written by delmesh
# in every format it writes (when build/delmesh exists).
seeds=$build/seeds
mkdir -p "$seeds"
if [ -x "$root/build/delmesh" ] && [ -f "$root/tests/data/tristrip_box.ply" ]; then
  "$root/build/delmesh" mesh "$root/tests/data/tristrip_box.ply" -o "$seeds/box.vtu" -o "$seeds/box.msh" \
    -o "$seeds/box.mesh" -o "$seeds/box.face" --quiet >/dev/null 2>&1 || true
  printf '1\n0.5\n' >"$seeds/one.mtr"
fi

extensions_of() {
  case $1 in
    off) echo off ;; obj) echo obj ;; stl) echo stl ;; ply|ply_points) echo ply ;;
    poly) echo poly ;; smesh) echo smesh ;; medit_plc|medit_mesh) echo mesh ;;
    node_points) echo node ;; xyz) echo "xyz txt csv" ;; mtr) echo mtr ;; ele) echo ele ;;
    vtu) echo vtu ;; msh) echo msh ;;
  esac
}

for r in "${readers[@]}"; do
  corpus=$build/corpus/$r
  artifacts=$build/artifacts/$r
  mkdir -p "$corpus" "$artifacts"
  for ext in $(extensions_of "$r"); do
    for dir in "$root/../shared/data" "$root/tests/data" "$root/bench/fuzz/seeds" "$seeds"; do
      [ -d "$dir" ] || continue
      # Seeds above 64 kB slow every mutation down; the small files cover the syntax.
      find "$dir" -type f -name "*.$ext" -size -64k -exec cp -n {} "$corpus/" \; 2>/dev/null || true
    done
  done
  dict=
  case $r in
    msh) dict=msh ;; medit_mesh|medit_plc) dict=mesh ;; ply|ply_points) dict=ply ;; vtu) dict=vtu ;;
    off) dict=off ;; obj) dict=obj ;; stl) dict=stl ;; *) dict=tetgen ;;
  esac
  echo "== $r: ${seconds}s, $(ls "$corpus" | wc -l) seeds"
  "$build/bench/fuzz/fuzz_$r" "$corpus" -dict="$root/bench/fuzz/dict/$dict.dict" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" 2>"$build/fuzz_$r.log" || true
  grep -E "stat::number_of_executed_units|ERROR|SUMMARY" "$build/fuzz_$r.log" | head -5 || true
  ls "$artifacts"
done
