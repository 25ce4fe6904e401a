#!/usr/bin/env bash
# Quality meshing of real inputs, every result measured the same way: `delmesh mesh
# --radius-edge 1.414` against `tetgen -pq1.414` and, when installed, gmsh's HXT volume mesher,
# then `delmesh quality --json` on each output.
#
# Usage: bench/compare_quality.sh [INPUT...]
#   Default inputs: tetgen-tests/testingdrafts/stanfordbunny.smesh, tetgen-tests/cgal/u_arch.off,
#   tetgen-tests/meshlab/casting.off, tetgen-tests/tetgen/example.poly (from ../shared/data) and the
#   MOS transistor of `delmesh demo`, exported with `delmesh demo --poly`.
# Environment: DELMESH=path/to/delmesh (default build/delmesh), TETGEN (default tetgen),
#              GMSH (default gmsh; runs are skipped when it is not installed), GMSH_THREADS
#              (default 1), RATIO radius-edge bound (default 1.414), DATA (default
#              ../shared/data), TIMEOUT seconds per run (default 120), WORKDIR (default a fresh
#              temporary directory, removed at the end), SVGDIR (when set, `delmesh quality
#              --svg` draws each output's histograms into SVGDIR/INPUT.TOOL.svg).
#
# Runs: delmesh mesh IN --radius-edge R -o IN.delmesh.vtu (refinement and improvement), the
# same with --delaunay (row delmesh-dt: refinement alone, the mesh stays Delaunay); tetgen -pqR -Q (-pqRaA for a .poly,
# so the region list's volume bounds apply to both) on a copy of IN in the
# work directory (its IN.1.node/.1.ele are read back); gmsh -3 -algo hxt on a .geo that merges
# an STL of the input's boundary (Merge, Surface Loop, Volume), which gmsh meshes keeping the
# boundary triangles as they are; the .msh 2.2 output is rewritten as .node/.ele for delmesh.
# gmsh runs only for inputs whose boundary is a list of triangles (OFF, NOFF, .smesh with
# triangle facets, STL); .poly inputs (facets of several polygons, holes, several regions) are
# skipped and the table says so. gmsh has no radius-edge bound: it is the mesher's default
# sizing from the boundary, shown for scale.
# Seconds are wall time of the mesher's process (reading and writing included), measured around
# each run; the STL/.geo preparation and the .msh rewrite are not timed. The quality columns
# come from `delmesh quality --json` for every tool: min dihedral and its 1st percentile
# (nearest rank) in degrees, the count of tets whose smallest dihedral angle is below 10
# degrees, and the largest radius-edge ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/common.sh

delmesh=${DELMESH:-build/delmesh}
tetgen=${TETGEN:-tetgen}
gmsh=${GMSH:-gmsh}
gmsh_threads=${GMSH_THREADS:-1}
ratio=${RATIO:-1.414}
data=${DATA:-../shared/data}
limit=${TIMEOUT:-120}
python=/usr/bin/python3

[ -x "$delmesh" ] || { echo "compare_quality: $delmesh not found (build first, or set DELMESH)" >&2; exit 1; }
command -v "$tetgen" >/dev/null || { echo "compare_quality: tetgen not found (apt-get install tetgen)" >&2; exit 1; }
[ -x "$python" ] || { echo "compare_quality: $python not found (reads the JSON reports)" >&2; exit 1; }
have_gmsh=0
if command -v "$gmsh" >/dev/null; then have_gmsh=1; else echo "compare_quality: $gmsh not found, gmsh runs skipped" >&2; fi
[ -z "${SVGDIR:-}" ] || mkdir -p "$SVGDIR"

bench_workdir

inputs=("$@")
if [ ${#inputs[@]} -eq 0 ]; then
  bench_default_inputs compare_quality tetgen-tests/testingdrafts/stanfordbunny.smesh tetgen-tests/cgal/u_arch.off \
    tetgen-tests/meshlab/casting.off tetgen-tests/tetgen/example.poly
fi


# Boundary triangles of $1 as an ASCII STL in $2; fails (exit 1) when the input is not a list of
# triangles in a format this reads.
to_stl() {
  "$python" - "$1" "$2" <<'PY'
import sys
src, dst = sys.argv[1], sys.argv[2]
ext = src.rsplit('.', 1)[-1].lower()

def tokens(path):
    for line in open(path):
        line = line.split('#', 1)[0].split()
        if line:
            yield line

pts, tris = [], []
if ext == 'stl':  # ASCII or binary: gmsh reads both
    import shutil
    shutil.copyfile(src, dst)
    sys.exit(0)
elif ext == 'off':
    lines = tokens(src)
    head = next(lines)
    if head[0] not in ('OFF', 'NOFF', 'COFF', 'CNOFF'):
        sys.exit(1)
    counts = head[1:] if len(head) > 1 else next(lines)
    nv, nf = int(counts[0]), int(counts[1])
    for _ in range(nv):
        pts.append([float(x) for x in next(lines)[:3]])
    for _ in range(nf):
        f = next(lines)
        if int(f[0]) != 3:
            sys.exit(1)
        tris.append([int(x) for x in f[1:4]])
elif ext == 'smesh':
    lines = tokens(src)
    nv = int(next(lines)[0])
    first = None
    for _ in range(nv):
        p = next(lines)
        first = int(p[0]) if first is None else first
        pts.append([float(x) for x in p[1:4]])
    nf = int(next(lines)[0])
    for _ in range(nf):
        f = next(lines)
        if int(f[0]) != 3:
            sys.exit(1)
        tris.append([int(x) - first for x in f[1:4]])
else:
    sys.exit(1)

with open(dst, 'w') as out:
    out.write('solid boundary\n')
    for t in tris:
        a, b, c = (pts[i] for i in t)
        u = [b[k] - a[k] for k in range(3)]
        v = [c[k] - a[k] for k in range(3)]
        n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        out.write('facet normal %.17g %.17g %.17g\n outer loop\n' % tuple(n))
        for p in (a, b, c):
            out.write('  vertex %.17g %.17g %.17g\n' % tuple(p))
        out.write(' endloop\nendfacet\n')
    out.write('endsolid boundary\n')
PY
}

# gmsh's .msh 2.2 ASCII ($1) as TetGen .node/.ele with base name $2 (linear tets only).
msh_to_tetgen() {
  "$python" - "$1" "$2" <<'PY'
import sys
src, base = sys.argv[1], sys.argv[2]
lines = iter(open(src).read().split('\n'))
nodes, tets = [], []
for line in lines:
    if line.startswith('$Nodes'):
        n = int(next(lines))
        for _ in range(n):
            f = next(lines).split()
            nodes.append((int(f[0]), f[1], f[2], f[3]))
    elif line.startswith('$Elements'):
        n = int(next(lines))
        for _ in range(n):
            f = next(lines).split()
            if f[1] == '4':  # 4-node tetrahedron
                ntags = int(f[2])
                tets.append(f[3 + ntags:7 + ntags])
index = {tag: i for i, (tag, _, _, _) in enumerate(nodes)}
with open(base + '.node', 'w') as out:
    out.write('%d 3 0 0\n' % len(nodes))
    for i, (_, x, y, z) in enumerate(nodes):
        out.write('%d %s %s %s\n' % (i, x, y, z))
with open(base + '.ele', 'w') as out:
    out.write('%d 4 0\n' % len(tets))
    for i, t in enumerate(tets):
        out.write('%d %s\n' % (i, ' '.join(str(index[int(v)]) for v in t)))
PY
}

# Quality columns of mesh $1 (label $2 for the SVG): "tets min p1 below10 max_re".
measure() {
  local mesh=$1 label=$2 svg=()
  [ -z "${SVGDIR:-}" ] || svg=(--svg "$SVGDIR/$label.svg")
  if ! "$delmesh" quality "$mesh" --json "${svg[@]}" >"$work/q.json" 2>"$work/q.err"; then
    echo "unreadable - - - -"; sed 's/^/    /' "$work/q.err" | head -3 >&2; return
  fi
  "$python" -c '
import json, sys
r = json.load(open(sys.argv[1]))
f = lambda x, p: "inf" if x is None else ("%.*f" % (p, x))
below = dict(zip(r["low_angle_thresholds"], r["num_min_dihedral_below"]))
print(r["num_tets"], f(r["min_dihedral"], 2), f(r["min_dihedral_p1"], 2), below[10], ("inf" if r["max_radius_edge"] is None else "%.4g" % r["max_radius_edge"]))
' "$work/q.json"
}

# Runs "$@" under the timeout with output in $work/run.txt; prints the wall seconds or
# "timeout" / "failed(N)".
timed() {
  local t0 t1 rc=0
  t0=$(now)
  timeout "$limit" "$@" >"$work/run.txt" 2>&1 || rc=$?
  t1=$(now)
  if [ $rc -eq 124 ]; then echo "timeout"; return; fi
  if [ $rc -ne 0 ]; then echo "failed($rc)"; sed 's/^/    /' "$work/run.txt" | tail -3 >&2; return; fi
  elapsed "$t0" "$t1"
}

rows=()
row() { rows+=("$(printf '%-22s %-10s %10s %9s %9s %9s %9s %11s' "$@")"); }

for src in "${inputs[@]}"; do
  name=$(basename "$src")
  stem=${name%.*}
  copy=$work/$name
  [ "$src" -ef "$copy" ] || cp "$src" "$copy"

  echo "$name: delmesh..." >&2
  out=$work/$stem.delmesh.vtu
  s=$(timed "$delmesh" mesh "$copy" --radius-edge "$ratio" -o "$out" --quiet)
  if [[ $s =~ ^[0-9] ]]; then read -r tets dmin p1 b10 re < <(measure "$out" "$stem.delmesh"); else tets=- dmin=- p1=- b10=- re=-; fi
  row "$name" delmesh "$tets" "$s" "$dmin" "$p1" "$b10" "$re"

  # Refinement alone (the Delaunay mesh before improvement), for the time of that stage.
  echo "$name: delmesh --delaunay..." >&2
  out=$work/$stem.delmesh-dt.vtu
  s=$(timed "$delmesh" mesh "$copy" --radius-edge "$ratio" --delaunay -o "$out" --quiet)
  if [[ $s =~ ^[0-9] ]]; then read -r tets dmin p1 b10 re < <(measure "$out" "$stem.delmesh-dt"); else tets=- dmin=- p1=- b10=- re=-; fi
  row "$name" delmesh-dt "$tets" "$s" "$dmin" "$p1" "$b10" "$re"

  echo "$name: tetgen..." >&2
  # A .poly's region list may carry volume bounds, which delmesh applies by default: TetGen
  # applies them with -a (no number) and the region attributes with -A.
  switches=-pq"$ratio"
  [[ $name == *.poly ]] && switches+=aA
  s=$(cd "$work" && timed "$tetgen" "$switches" -Q "$name")
  out=$work/$stem.1.ele
  if [[ $s =~ ^[0-9] ]]; then read -r tets dmin p1 b10 re < <(measure "$out" "$stem.tetgen"); else tets=- dmin=- p1=- b10=- re=-; fi
  row "$name" tetgen "$tets" "$s" "$dmin" "$p1" "$b10" "$re"

  if [ $have_gmsh -eq 1 ]; then
    if to_stl "$copy" "$work/$stem.stl" 2>/dev/null; then
      echo "$name: gmsh..." >&2
      printf 'Merge "%s.stl";\nSurface Loop(1) = {1};\nVolume(1) = {1};\n' "$stem" >"$work/$stem.geo"
      s=$(cd "$work" && timed "$gmsh" -3 -algo hxt -nt "$gmsh_threads" -format msh22 -v 2 \
            -o "$stem.gmsh.msh" "$stem.geo")
      if [[ $s =~ ^[0-9] ]]; then
        msh_to_tetgen "$work/$stem.gmsh.msh" "$work/$stem.gmsh"
        read -r tets dmin p1 b10 re < <(measure "$work/$stem.gmsh.ele" "$stem.gmsh")
      else
        tets=- dmin=- p1=- b10=- re=-
      fi
      row "$name" gmsh-hxt "$tets" "$s" "$dmin" "$p1" "$b10" "$re"
    else
      row "$name" gmsh-hxt "skipped" "-" "-" "-" "-" "(no STL)"
    fi
  fi
done

echo
echo "quality meshing, radius-edge bound $ratio ($(nproc) cores, $(uname -m)); seconds are wall time per run;"
echo "quality by delmesh quality: min dihedral and 1st percentile in degrees, tets with min dihedral < 10"
printf '%-22s %-10s %10s %9s %9s %9s %9s %11s\n' "input" "tool" "tets" "s" "min dih" "p1 dih" "<10 deg" "max r-e"
for r in "${rows[@]}"; do echo "$r"; done
