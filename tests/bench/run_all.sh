#!/usr/bin/env bash
# Runs every benchmark program with the settings docs/benchmarks.md quotes, writes their CSV
# output to docs/benchmarks/<name>.csv (replacing the old files), records the machine in
# docs/benchmarks/machine.csv, and rewrites each table of docs/benchmarks.md from its CSV (the
# lines between <!-- table:<name> --> and <!-- /table:<name> -->). Takes about half an hour on
# two cores; run it on an otherwise idle machine, from anywhere.
#
# Usage: tests/bench/run_all.sh [BUILD_DIR]        (default: build)
#        tests/bench/run_all.sh --tables-only      (only rewrite the tables from the CSVs)
# The work-precision sweep takes hours; this script redraws it from resources/work_precision.csv
# (bench_work_precision --replot). To measure it anew, run the command in docs/benchmarks.md.
# The LAMMPS comparison runs when Debian's lammps package is installed (apt-get install lammps).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$top/docs/benchmarks"
doc="$top/docs/benchmarks.md"

# Replaces the lines between the markers of every table in docs/benchmarks.md with a Markdown
# table made from docs/benchmarks/<name>.csv (its first line the header; '#' lines skipped); a
# table whose CSV is missing is left as it is.
rewrite_tables() {
  local tmp
  tmp="$(mktemp)"
  awk -v dir="$out" '
    function cells(line,   n, f, i, row) {
      n = split(line, f, ","); row = "|"
      for (i = 1; i <= n; i++) row = row " " f[i] " |"
      return row
    }
    function table(file,   line, n, f, i, rule, rows) {
      rows = 0
      while ((getline line < file) > 0) {
        if (line ~ /^#/) continue
        print cells(line)
        if (rows++ == 0) {
          n = split(line, f, ","); rule = "|"
          for (i = 1; i <= n; i++) rule = rule " --- |"
          print rule
        }
      }
      close(file)
      return rows
    }
    /^<!-- table:[a-z0-9_]+ -->$/ {
      print; name = $2; sub(/^table:/, "", name)
      file = dir "/" name ".csv"
      if ((getline probe < file) > 0) { close(file); table(file); skipping = 1 }
      next
    }
    /^<!-- \/table:[a-z0-9_]+ -->$/ { skipping = 0; print; next }
    !skipping { print }' "$doc" > "$tmp"
  mv "$tmp" "$doc"
}

if [ "${1:-}" = "--tables-only" ]; then
  rewrite_tables
  exit 0
fi

build="$(cd "${1:-$top/build}" && pwd)"
bench="$build/tests/bench"
[ -x "$bench/bench_engine" ] || { echo "run_all.sh: no benchmarks in $bench (build first)" >&2; exit 2; }
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
states="$top/bench-packings/states"
mkdir -p "$states"
cd "$top"  # the packings are cached in bench-packings/
export QT_QPA_PLATFORM=offscreen

# run NAME COMMAND...: the command's CSV (stdout) to docs/benchmarks/NAME.csv, its log to stderr.
run() {
  local name=$1
  shift
  echo "== $name: $*" >&2
  "$@" > "$work/$name.csv" 2> "$work/$name.log" || { cat "$work/$name.log" >&2; exit 1; }
  mv "$work/$name.csv" "$out/$name.csv"
}

{
  echo "what,value"
  echo "cpu,$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//; s/,/ /g')"
  echo "cpus,$(nproc)"
  echo "memory_gib,$(awk '/MemTotal/ {printf "%.0f", $2 / 1048576}' /proc/meminfo)"
  echo "os,$(. /etc/os-release && echo "$PRETTY_NAME")"
  echo "compiler,$(c++ --version | head -1 | sed 's/,/ /g')"
  echo "commit,$(git -C "$top" rev-parse --short HEAD 2> /dev/null || echo unknown)"
} > "$out/machine.csv"

run host "$bench/bench_host" --samples 3 --pause-s 2
run engine "$bench/bench_engine" --n 1000,4000,16000,64000 --steps 2000 --repeat 3 --states "$states"
run threads_1000 "$bench/bench_threads" --state "$states/flow_1000.h5" --steps 20000 --rounds 2 --blocks 0 --sleeping 0
run threads_16000 "$bench/bench_threads" --state "$states/flow_16000.h5" --steps 2000 --rounds 2 --blocks 0 --sleeping 0
run layout "$bench/bench_layout" --n 1000,16000 --steps 2000 --repeat 3
run sleep "$bench/bench_sleep" --n 1000 --steps 100000
run packing "$bench/bench_packing" --n 1000,4000,16000
run render "$bench/bench_render"
run analysis "$bench/bench_analysis"
"$bench/bench_work_precision" --replot "$top/resources/work_precision.csv" --out "$work/work_precision" \
  > /dev/null 2> "$work/work_precision.log"
grep -v '^#' "$work/work_precision.csv" > "$out/work_precision.csv"
cp "$work/work_precision.png" "$out/work_precision.png"
if command -v lmp > /dev/null; then
  run lammps "$top/tests/bench/lammps/compare.sh" "$build" 1000,16000 10000
else
  echo "== lammps: skipped (no lmp; apt-get install lammps), docs/benchmarks/lammps.csv kept" >&2
fi
rewrite_tables
echo "run_all.sh: wrote $out/*.csv and the tables of $doc" >&2
