# Shared pieces of the bench/compare_*.sh scripts; sourced after `cd` to the repository root.

# Sets $work: $WORKDIR when given (created, kept), else a temporary directory removed on exit.
bench_workdir() {
  if [ -n "${WORKDIR:-}" ]; then
    work=$WORKDIR
    mkdir -p "$work"
  else
    work=$(mktemp -d)
    trap 'rm -rf "$work"' EXIT
  fi
}

# bench_default_inputs NAME FILE...: appends each FILE of $data that exists to the array
# `inputs` (a missing one is reported, with NAME, and skipped), then the MOS transistor of
# `delmesh demo` exported to $work/mosfet.poly. Needs $data, $delmesh and $work.
bench_default_inputs() {
  local name=$1 f
  shift
  for f in "$@"; do
    if [ -f "$data/$f" ]; then inputs+=("$data/$f"); else echo "$name: $data/$f missing, skipped" >&2; fi
  done
  "$delmesh" demo --quiet -o "" --poly "$work/mosfet.poly" >/dev/null
  inputs+=("$work/mosfet.poly")
}

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f", b - a }'; }
