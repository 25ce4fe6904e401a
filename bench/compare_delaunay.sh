#!/usr/bin/env bash
# Delaunay tetrahedralization of N uniform random points: delmesh against TetGen 1.5.
#
# Usage: bench/compare_delaunay.sh [N] [SEED]      (N defaults to 1000000)
# Environment: DELMESH=path/to/delmesh (default build/delmesh), TETGEN (default tetgen),
#              WORKDIR (default a fresh temporary directory, removed at the end).
#
# Both programs read the same .node file and write nothing (delmesh: no -o; tetgen: -NEF), and
# run one after the other under /usr/bin/time -v, which gives the wall time and the peak
# resident memory. Each program's own kernel time is shown too (delmesh: sort + insert from its
# JSON report; TetGen: "Delaunay seconds"), as are the tet counts, which must agree for points
# in general position.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/common.sh

n=${1:-1000000}
seed=${2:-1}
delmesh=${DELMESH:-build/delmesh}
tetgen=${TETGEN:-tetgen}

[ -x "$delmesh" ] || { echo "compare_delaunay: $delmesh not found (build first, or set DELMESH)" >&2; exit 1; }
command -v "$tetgen" >/dev/null || { echo "compare_delaunay: tetgen not found (apt-get install tetgen)" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "compare_delaunay: /usr/bin/time not found (apt-get install time)" >&2; exit 1; }

bench_workdir
pts=$work/pts.node

echo "generating $n uniform points in the unit cube (seed $seed)..."
awk -v n="$n" -v seed="$seed" 'BEGIN {
  srand(seed)
  printf "%d 3 0 0\n", n
  for (i = 1; i <= n; i++) printf "%d %.17g %.17g %.17g\n", i, rand(), rand(), rand()
}' > "$pts"

# Wall seconds and peak RSS (KiB) from /usr/bin/time -v's report.
wall_of() {
  awk -F': ' '/Elapsed \(wall clock\)/ {
    n = split($2, t, ":"); s = 0
    for (i = 1; i <= n; i++) s = s * 60 + t[i]
    print s }' "$1"
}
rss_of() { awk -F': ' '/Maximum resident set size/ { print $2 }' "$1"; }

echo "running delmesh..."
/usr/bin/time -v -o "$work/delmesh.time" "$delmesh" delaunay "$pts" --json > "$work/delmesh.json"
echo "running tetgen..."
/usr/bin/time -v -o "$work/tetgen.time" "$tetgen" -NEF "$pts" > "$work/tetgen.out"

d_wall=$(wall_of "$work/delmesh.time")
t_wall=$(wall_of "$work/tetgen.time")
d_rss=$(rss_of "$work/delmesh.time")
t_rss=$(rss_of "$work/tetgen.time")
# delmesh's JSON: "seconds":{"read":..,"sort":..,"insert":..,...}, "tets":..
json=$(cat "$work/delmesh.json")
num() { printf '%s' "$json" | grep -o "\"$1\":[0-9.e+-]*" | head -1 | cut -d: -f2; }
d_kernel=$(awk -v a="$(num sort)" -v b="$(num insert)" 'BEGIN { printf "%.3f", a + b }')
d_tets=$(num tets)
t_kernel=$(awk '/^Delaunay seconds:/ { print $3 }' "$work/tetgen.out")
t_tets=$(awk '/Mesh tetrahedra:/ { print $3 }' "$work/tetgen.out")

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "-" }'; }
mib() { awk -v k="$1" 'BEGIN { printf "%.1f", k / 1024 }'; }

echo
echo "Delaunay tetrahedralization of $n uniform points ($(nproc) cores, $(uname -m))"
printf '%-22s %14s %14s %16s\n' "" "delmesh" "tetgen -NEF" "tetgen/delmesh"
printf '%-22s %14s %14s %16s\n' "wall time (s)" "$d_wall" "$t_wall" "$(ratio "$t_wall" "$d_wall")"
printf '%-22s %14s %14s %16s\n' "kernel time (s)" "$d_kernel" "$t_kernel" "$(ratio "$t_kernel" "$d_kernel")"
printf '%-22s %14s %14s %16s\n' "peak memory (MiB)" "$(mib "$d_rss")" "$(mib "$t_rss")" "$(ratio "$t_rss" "$d_rss")"
printf '%-22s %14s %14s\n' "tetrahedra" "$d_tets" "$t_tets"
if [ "$d_tets" != "$t_tets" ]; then
  echo "note: the tet counts differ"
fi
