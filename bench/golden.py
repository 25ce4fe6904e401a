#!/usr/bin/python3
"""Canonical outputs of `delmesh mesh` on a sweep of inputs, to prove that a change keeps them.

  bench/golden.py record BIN DIR [-j N] [--quick]   run BIN on every input, write DIR/golden.tsv
  bench/golden.py compare DIR_A DIR_B               exit 1 when any row differs
  bench/golden.py outcomes BIN FILE                 write the expected-outcome manifest the
                                                    data tests read (tests/data/expected_outcomes.tsv)

Inputs: the built-in demo (written by `BIN demo --poly`), every 3D input of ../shared/data
(tetgen-tests, thingi10k-small, multi-region-gmsh) and tests/data/*.poly|*.off|*.stl; each
without a bound and at -q1.414 (refinement and improvement). A row holds the exit code, the
first line of the error when there is one, the counts, and a SHA-256 of the canonical mesh:
every tet as its four vertices' coordinates (%.17g, sorted) with its region, every boundary
face as its three vertices' coordinates (sorted) with its marker, all lines sorted. The hash
does not depend on vertex or tet numbering, only on the geometry, regions and markers.
"""
import hashlib
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "data")
SETTINGS = [("plain", []), ("q1.414", ["-q1.414"])]
EXTS = (".poly", ".smesh", ".off", ".stl", ".ply", ".obj", ".mesh")


def inputs(quick):
    found = []
    for sub in ("tetgen-tests", "multi-region-gmsh", "thingi10k-small"):
        base = os.path.join(SHARED, sub)
        for dirpath, _, files in sorted(os.walk(base)):
            for f in sorted(files):
                if f.endswith(EXTS):
                    found.append(os.path.join(dirpath, f))
    data = os.path.join(ROOT, "tests", "data")
    if os.path.isdir(data):
        for dirpath, _, files in sorted(os.walk(data)):
            for f in sorted(files):
                if f.endswith(EXTS):
                    found.append(os.path.join(dirpath, f))
    if quick:
        found = [p for p in found if "thingi10k-small" not in p or "/clean/" in p]
    return found


def read_rows(path, skip_comments=True):
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].split()
            if line:
                yield line


def canonical(base):
    nodes = list(read_rows(base + ".node"))
    n, dim, nattr, nbm = (int(x) for x in nodes[0][:4])
    first = int(nodes[1][0]) if n else 0
    coords = {}
    for row in nodes[1:1 + n]:
        coords[int(row[0])] = "%.17g %.17g %.17g" % tuple(float(x) for x in row[1:4])
    lines = []
    ele = list(read_rows(base + ".ele"))
    ntet, per, nattr = (int(x) for x in ele[0][:3])
    for row in ele[1:1 + ntet]:
        vs = sorted(coords[int(v)] for v in row[1:5])
        region = row[5] if nattr else "-"
        lines.append("T " + " | ".join(vs) + " r " + region)
    nface = 0
    if os.path.exists(base + ".face"):
        face = list(read_rows(base + ".face"))
        nface, bm = (int(x) for x in face[0][:2])
        for row in face[1:1 + nface]:
            vs = sorted(coords[int(v)] for v in row[1:4])
            marker = row[4] if bm else "-"
            lines.append("F " + " | ".join(vs) + " m " + marker)
    lines.sort()
    digest = hashlib.sha256("\n".join(lines).encode()).hexdigest()[:24]
    return n, ntet, nface, digest


def run_one(binary, path, setting, flags, tmp):
    name = os.path.relpath(path, os.path.dirname(ROOT)).replace("/", "_")
    base = os.path.join(tmp, name + "." + setting)
    cmd = [binary, "mesh", path, "--quiet", "-o", base + ".node"] + flags
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
        code = p.returncode
        err = p.stderr.strip().splitlines()
        first = err[0] if err else ""
    except subprocess.TimeoutExpired:
        code, first = "timeout", ""
    if path.startswith(tmp):
        label = "demo/mosfet.poly"
    elif path.startswith(ROOT + os.sep):
        label = os.path.relpath(path, ROOT)
    else:
        label = os.path.relpath(path, os.path.dirname(ROOT))
    key = label + "\t" + setting
    if code != 0:
        return key + "\t%s\t%s" % (code, first.replace("\t", " "))
    counts = canonical(base)
    for ext in (".node", ".ele", ".face"):
        if os.path.exists(base + ext):
            os.remove(base + ext)
    return key + "\t0\t%d vertices %d tets %d faces\t%s" % counts


def record(binary, out, jobs, quick):
    os.makedirs(out, exist_ok=True)
    binary = os.path.abspath(binary)
    with tempfile.TemporaryDirectory() as tmp:
        demo = os.path.join(tmp, "demo_mosfet.poly")
        subprocess.run([binary, "demo", "-o", tmp, "--quiet", "--poly", demo], check=True,
                       capture_output=True)
        paths = [demo] + inputs(quick)
        tasks = [(p, s, f) for p in paths for s, f in SETTINGS]
        with ThreadPoolExecutor(jobs) as pool:
            rows = list(pool.map(lambda t: run_one(binary, t[0], t[1], t[2], tmp), tasks))
    with open(os.path.join(out, "golden.tsv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    ok = sum(1 for r in rows if r.split("\t")[2] == "0")
    print("%d runs, %d meshed, %d refused -> %s" % (len(rows), ok, len(rows) - ok,
                                                     os.path.join(out, "golden.tsv")))


def compare(a, b):
    def load(d):
        rows = {}
        with open(os.path.join(d, "golden.tsv")) as f:
            for line in f:
                parts = line.rstrip("\n").split("\t")
                rows[(parts[0], parts[1])] = parts[2:]
        return rows
    ra, rb = load(a), load(b)
    bad = 0
    for key in sorted(set(ra) & set(rb)):
        if ra[key] != rb[key]:
            bad += 1
            print("DIFF %s %s\n  a: %s\n  b: %s" % (key[0], key[1], ra[key], rb[key]))
    for key in sorted(set(ra) ^ set(rb)):
        side = "only in a" if key in ra else "only in b"
        print("%s: %s %s %s" % (side, key[0], key[1], (ra.get(key) or rb.get(key))[:2]))
    print("%d rows in both, %d differ; %d only in one" % (len(set(ra) & set(rb)), bad,
                                                         len(set(ra) ^ set(rb))))
    return 1 if bad else 0


# PlcProblemKind names (to_string in src/surface/plc_check.cpp).
KINDS = ["invalid input", "duplicate vertex", "degenerate facet", "duplicate facet",
         "non-planar facet", "invalid facet", "open edge", "non-manifold edge",
         "inconsistent orientation", "non-manifold vertex", "intersecting facets"]


def outcome_of(binary, path):
    """(outcome, detail) of `BIN mesh path`: mesh / invalid (the error kinds of the report) /
    surface, empty, other (a distinctive part of the message)."""
    p = subprocess.run([binary, "mesh", path, "--quiet", "--json"], capture_output=True,
                       text=True, timeout=900)
    if p.returncode == 0:
        regions = p.stdout.count('"id":')
        return "mesh", "%d regions" % regions
    err = p.stderr
    if "invalid input:" in err:
        kinds = []
        for line in err.splitlines():
            line = line.strip()
            if line.endswith("(error)"):
                label = line[:-len("(error)")]
                kind = next((k for k in KINDS if k.split()[-1][:6] in label and
                             k.split()[0][:6] in label), label)
                kinds.append(kind)
        return "invalid", ",".join(sorted(set(kinds)))
    for key, name in (("coincide in the facet's plane", "surface"),
                      ("Steiner points", "surface"), ("not finite or outside", "surface"),
                      ("no region", "empty")):
        if key in err:
            return name, key
    return "other", err.strip().splitlines()[0][:80] if err.strip() else ""


def outcomes(binary, out):
    rows = []
    base = SHARED
    for path in inputs(False):
        if not path.startswith(base + os.sep):
            continue
        outcome, detail = outcome_of(binary, path)
        rows.append("%s\t%s\t%s" % (os.path.relpath(path, base), outcome, detail))
    with open(out, "w") as f:
        f.write("# Expected outcome of meshing each input of ../shared/data (no bound): mesh, or\n"
                "# invalid (the input check's error kinds), surface (the conforming surface\n"
                "# fails; part of the message), empty. Written by bench/golden.py outcomes;\n"
                "# read by the data tests, which fail on any other outcome.\n")
        f.write("\n".join(rows) + "\n")
    print("%d inputs -> %s" % (len(rows), out))


def main(argv):
    if len(argv) >= 4 and argv[1] == "record":
        jobs = 2
        if "-j" in argv:
            jobs = int(argv[argv.index("-j") + 1])
        record(argv[2], argv[3], jobs, "--quick" in argv)
        return 0
    if len(argv) == 4 and argv[1] == "outcomes":
        outcomes(os.path.abspath(argv[2]), argv[3])
        return 0
    if len(argv) == 4 and argv[1] == "compare":
        return compare(argv[2], argv[3])
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
