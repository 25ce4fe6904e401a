#!/usr/bin/env bash
# Boundary-conforming meshing of real inputs: `delmesh mesh` (insert fill and front fill)
# against `tetgen -p` (constrained Delaunay tetrahedralization of the PLC, no quality bound).
#
# Usage: bench/compare_mesh.sh [INPUT...]
#   Default inputs: tetgen-tests/testingdrafts/stanfordbunny.smesh, tetgen-tests/meshlab/casting.off,
#   tetgen-tests/cgal/u_arch.off, tetgen-tests/tetgen/example.poly (from ../shared/data) and the MOS
#   transistor of `delmesh demo`, exported with `delmesh demo --poly`.
# Environment: DELMESH=path/to/delmesh (default build/delmesh), TETGEN (default tetgen),
#              DATA (default ../shared/data), TIMEOUT seconds per run (default 300),
#              WORKDIR (default a fresh temporary directory, removed at the end),
#              RUNS (default 1): runs per tool and input, interleaved; the median is printed.
#
# Each input is copied into the work directory (tetgen writes its results next to its input).
# delmesh runs with --json --quiet and writes nothing; tetgen runs with -pNEF (no output files) and
# its "Mesh tetrahedra" line gives the count. Times are wall seconds of the whole process
# (reading included), measured around each run; with RUNS > 1 the three tools take turns, so a
# change of load on a shared machine hits them alike. The tet counts differ by design: delmesh's
# mesh is conforming Delaunay (Steiner points on the surface until every surface triangle is a
# Delaunay face), TetGen's is constrained Delaunay (no Steiner points unless needed).
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/common.sh

delmesh=${DELMESH:-build/delmesh}
tetgen=${TETGEN:-tetgen}
data=${DATA:-../shared/data}
limit=${TIMEOUT:-300}
runs=${RUNS:-1}

[ -x "$delmesh" ] || { echo "compare_mesh: $delmesh not found (build first, or set DELMESH)" >&2; exit 1; }
command -v "$tetgen" >/dev/null || { echo "compare_mesh: tetgen not found (apt-get install tetgen)" >&2; exit 1; }

bench_workdir

inputs=("$@")
if [ ${#inputs[@]} -eq 0 ]; then
  bench_default_inputs compare_mesh tetgen-tests/testingdrafts/stanfordbunny.smesh tetgen-tests/meshlab/casting.off \
    tetgen-tests/cgal/u_arch.off tetgen-tests/tetgen/example.poly
fi

# median of the numbers on standard input ("-" when there is none)
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "-"; else if (NR % 2) print v[(NR + 1) / 2]; else printf "%.3f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (a ~ /^[0-9.]+$/ && b ~ /^[0-9.]+$/ && b > 0) printf "%.2f", a / b; else print "-" }'; }

# Runs delmesh mesh on $1 with fill $2; prints "tets seconds" (or "failed(N) -", "timeout -").
run_delmesh() {
  local in=$1 fill=$2 t0 t1 rc=0
  t0=$(now)
  timeout "$limit" "$delmesh" mesh "$in" --fill "$fill" --json --quiet >"$work/out.json" 2>"$work/err.txt" || rc=$?
  t1=$(now)
  if [ $rc -eq 124 ]; then echo "timeout -"; return; fi
  if [ $rc -ne 0 ]; then echo "failed($rc) -"; sed 's/^/    /' "$work/err.txt" | head -3 >&2; return; fi
  echo "$(grep -o '"tets":[0-9]*' "$work/out.json" | head -1 | cut -d: -f2) $(elapsed "$t0" "$t1")"
}

run_tetgen() {
  local in=$1 t0 t1 rc=0
  t0=$(now)
  (cd "$work" && timeout "$limit" "$tetgen" -pNEF "$in" >"$work/tetgen.txt" 2>&1) || rc=$?
  t1=$(now)
  if [ $rc -eq 124 ]; then echo "timeout -"; return; fi
  if [ $rc -ne 0 ]; then echo "failed($rc) -"; return; fi
  echo "$(awk '/Mesh tetrahedra:/ { print $3 }' "$work/tetgen.txt") $(elapsed "$t0" "$t1")"
}

rows=()
for src in "${inputs[@]}"; do
  name=$(basename "$src")
  copy=$work/$name
  [ "$src" -ef "$copy" ] || cp "$src" "$copy"
  echo "meshing $name..." >&2
  i_all=() f_all=() t_all=()
  for ((r = 0; r < runs; ++r)); do
    read -r i_tets s < <(run_delmesh "$copy" insert) && i_all+=("$s")
    read -r f_tets s < <(run_delmesh "$copy" front) && f_all+=("$s")
    read -r t_tets s < <(run_tetgen "$name") && t_all+=("$s")
  done
  i_s=$(printf '%s\n' "${i_all[@]}" | { grep -v '^-$' || true; } | median)
  f_s=$(printf '%s\n' "${f_all[@]}" | { grep -v '^-$' || true; } | median)
  t_s=$(printf '%s\n' "${t_all[@]}" | { grep -v '^-$' || true; } | median)
  rows+=("$(printf '%-22s %10s %8s %10s %8s %10s %8s %9s %9s' "$name" "$i_tets" "$i_s" "$f_tets" \
    "$f_s" "$t_tets" "$t_s" "$(ratio "$i_s" "$t_s")" "$(ratio "$f_s" "$t_s")")")
done

echo
echo "delmesh mesh vs tetgen -p ($(nproc) cores, $(uname -m), load $(cut -d' ' -f1-3 /proc/loadavg));" \
  "seconds are wall time per run, median of $runs"
printf '%-22s %19s %19s %19s %19s\n' "" "delmesh insert" "delmesh front" "tetgen -p" "ratio to tetgen"
printf '%-22s %10s %8s %10s %8s %10s %8s %9s %9s\n' "input" "tets" "s" "tets" "s" "tets" "s" "insert" "front"
for r in "${rows[@]}"; do echo "$r"; done
