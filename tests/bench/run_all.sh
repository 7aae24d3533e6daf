#!/usr/bin/env bash
# Runs the benchmark programs with the settings docs/benchmarks.md quotes, writes their CSV
# output to docs/benchmarks/<step>.csv (replacing the old files), records the machine in
# docs/benchmarks/machine.csv, and then rewrites from those CSVs each table of
# docs/benchmarks.md (the lines between <!-- table:<step> --> and <!-- /table:<step> -->) and
# the headline table of README.md (between <!-- headline --> and <!-- /headline -->).
# All steps take about 45 minutes on two cores; run them on an otherwise idle machine.
#
# Usage: tests/bench/run_all.sh [--build DIR] [STEP...]   (default: build/, every step)
#        tests/bench/run_all.sh --tables-only             (only rewrite the tables)
# Steps: host engine threads_1000 threads_16000 layout sleep packing render analysis
#        work_precision protocol lammps
# work_precision redraws resources/work_precision.csv (bench_work_precision --replot): the sweep
# itself takes hours, and docs/benchmarks.md gives its command. lammps needs Debian's lammps
# package (apt-get install lammps). protocol times pillarlab-cli on the study's N = 1000 run and
# on the fastest setting within the noise floor.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$top/docs/benchmarks"
doc="$top/docs/benchmarks.md"
readme="$top/README.md"
all_steps=(host engine threads_1000 threads_16000 layout sleep packing render analysis work_precision protocol lammps)

# replace_block FILE MARKER CONTENT_FILE: the lines between <!-- MARKER --> and <!-- /MARKER -->
# in FILE become CONTENT_FILE's.
replace_block() {
  local tmp
  tmp="$(mktemp)"
  awk -v start="<!-- $2 -->" -v end="<!-- /$2 -->" -v content="$3" '
    $0 == start { print; while ((getline line < content) > 0) print line; close(content); skipping = 1; next }
    $0 == end { skipping = 0 }
    !skipping { print }' "$1" > "$tmp"
  cat "$tmp" > "$1"
  rm -f "$tmp"
}

# A Markdown table from a CSV file: its first line the header; '#' lines skipped.
csv_to_table() {
  awk -F, '/^#/ { next }
    { row = "|"; for (i = 1; i <= NF; i++) row = row " " $i " |"; print row }
    !ruled { rule = "|"; for (i = 1; i <= NF; i++) rule = rule " --- |"; print rule; ruled = 1 }' "$1"
}

# The CSV cell of `column` in the first row whose `key_column` is `key`.
cell() {  # cell FILE KEY_COLUMN KEY COLUMN
  awk -F, -v kc="$2" -v key="$3" -v col="$4" '
    /^#/ { next }
    !header { for (i = 1; i <= NF; i++) idx[$i] = i; header = 1; next }
    $idx[kc] == key { print $idx[col]; exit }' "$1"
}

headline() {
  local f="$out"
  echo "| figure | today's build | measured by |"
  echo "| --- | --- | --- |"
  if [ -f "$f/engine.csv" ]; then
    echo "| plain step, one thread, N = 16000, in plastic flow | $(cell "$f/engine.csv" n 16000 ns_per_grain_step) ns per grain-step | \`bench_engine --n 1000,4000,16000,64000 --steps 2000 --repeat 3\` |"
    echo "| cost per grain-step, N = 64000 over N = 1000 | $(cell "$f/engine.csv" n 64000 ratio_to_first_n) | the same |"
  fi
  [ -f "$f/threads_16000.csv" ] &&
    echo "| two threads over one, N = 16000, the same bits | $(cell "$f/threads_16000.csv" variant two_threads ratio_to_one_thread)× | \`bench_threads --state flow_16000.h5 --blocks 0 --sleeping 0\` |"
  if [ -f "$f/protocol.csv" ]; then
    echo "| the study's protocol, N = 1000, ε 0 → 0.2 (5.8·10⁷ steps) | $(cell "$f/protocol.csv" run study wall_s) s | \`pillarlab-cli run --n 1000 --strain 0.2 --every 0.01\` |"
    echo "| the same at the fastest setting within the noise floor | $(cell "$f/protocol.csv" run fastest_within_noise wall_s) s | the same with \`--dt 4e-5 --speedup 30\` |"
  fi
  [ -f "$f/lammps.csv" ] &&
    echo "| LAMMPS (gran/hooke/history) on the same N = 16000 pillar | $(cell "$f/lammps.csv" n 16000 lammps_over_pillarlab)× as long | \`tests/bench/lammps/compare.sh\` |"
  [ -f "$f/packing.csv" ] &&
    echo "| a jammed packing of N = 16000 | $(cell "$f/packing.csv" n 16000 wall_s) s | \`bench_packing --n 16000\` |"
  [ -f "$f/render.csv" ] &&
    echo "| drawing 64000 grains at 1920×1080, software GL | $(cell "$f/render.csv" n 64000 ms_per_frame) ms | \`bench_render\` |"
  return 0
}

rewrite_tables() {
  local tmp name
  tmp="$(mktemp)"
  for name in $(grep -oE '^<!-- table:[a-z0-9_]+ -->$' "$doc" | sed -E 's/<!-- table:([a-z0-9_]+) -->/\1/'); do
    [ -f "$out/$name.csv" ] || continue
    csv_to_table "$out/$name.csv" > "$tmp"
    replace_block "$doc" "table:$name" "$tmp"
  done
  csv_to_table "$out/machine.csv" > "$tmp"
  replace_block "$doc" "table:machine" "$tmp"
  headline > "$tmp"
  replace_block "$readme" headline "$tmp"
  rm -f "$tmp"
}

build="$top/build"
steps=()
while [ $# -gt 0 ]; do
  case "$1" in
    --tables-only) rewrite_tables; exit 0 ;;
    --build) build="$2"; shift ;;
    *) steps+=("$1") ;;
  esac
  shift
done
[ ${#steps[@]} -gt 0 ] || steps=("${all_steps[@]}")
build="$(cd "$build" && pwd)"
bench="$build/tests/bench"
cli="$build/app/pillarlab-cli"
[ -x "$bench/bench_engine" ] || { echo "run_all.sh: no benchmarks in $bench (build first)" >&2; exit 2; }
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
states="$top/bench-packings/states"
mkdir -p "$states"
cd "$top"  # packings are cached in bench-packings/
export QT_QPA_PLATFORM=offscreen

# csv STEP COMMAND...: the command's CSV (stdout) becomes docs/benchmarks/STEP.csv.
csv() {
  local step=$1
  shift
  echo "== $step: $*" >&2
  "$@" > "$work/$step.csv" 2> "$work/$step.log" || { cat "$work/$step.log" >&2; exit 1; }
  mv "$work/$step.csv" "$out/$step.csv"
}

# Wall time of a pillarlab-cli run, and the sha256 of its stress-strain table (the same table
# bytes on every build that keeps the bits).
time_run() {  # time_run NAME OPTIONS...
  local name=$1
  shift
  local start end
  start=$(date +%s.%N)
  "$cli" run --n 1000 --seed 1 --strain 0.2 --every 0.01 --quiet --overwrite --out "$work/$name.h5" "$@" >&2
  end=$(date +%s.%N)
  echo "$name,$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}'),$(sha256sum "$work/$name.csv" | cut -d" " -f1)"
}

run_step() {
  case "$1" in
    host) csv host "$bench/bench_host" --samples 3 --pause-s 2 ;;
    engine) csv engine "$bench/bench_engine" --n 1000,4000,16000,64000 --steps 2000 --repeat 3 --states "$states" ;;
    threads_1000)
      [ -f "$states/flow_1000.h5" ] || run_step engine
      csv threads_1000 "$bench/bench_threads" --state "$states/flow_1000.h5" --steps 20000 --rounds 2 --blocks 0 --sleeping 0 ;;
    threads_16000)
      [ -f "$states/flow_16000.h5" ] || run_step engine
      csv threads_16000 "$bench/bench_threads" --state "$states/flow_16000.h5" --steps 2000 --rounds 2 --blocks 0 --sleeping 0 ;;
    layout) csv layout "$bench/bench_layout" --n 1000,16000 --steps 2000 --repeat 3 --tiles 4 ;;
    sleep) csv sleep "$bench/bench_sleep" --n 1000 --steps 100000 ;;
    packing) csv packing "$bench/bench_packing" --n 1000,4000,16000 ;;
    render) csv render "$bench/bench_render" ;;
    analysis) csv analysis "$bench/bench_analysis" ;;
    work_precision)
      echo "== work_precision: --replot resources/work_precision.csv" >&2
      "$bench/bench_work_precision" --replot "$top/resources/work_precision.csv" --out "$work/work_precision" \
        > /dev/null 2> "$work/work_precision.log"
      grep -v '^#' "$work/work_precision.csv" > "$out/work_precision.csv"
      cp "$work/work_precision.png" "$out/work_precision.png" ;;
    protocol)
      echo "== protocol: pillarlab-cli run --n 1000 --strain 0.2 --every 0.01 (study; fastest within the noise floor)" >&2
      {
        echo "run,wall_s,table_sha256"
        time_run study
        time_run fastest_within_noise --dt 4e-5 --speedup 30
      } > "$work/protocol.csv"
      mv "$work/protocol.csv" "$out/protocol.csv" ;;
    lammps)
      if command -v lmp > /dev/null; then
        csv lammps "$top/tests/bench/lammps/compare.sh" "$build" 1000,16000 10000
      else
        echo "== lammps: skipped (no lmp; apt-get install lammps); docs/benchmarks/lammps.csv kept" >&2
      fi ;;
    *) echo "run_all.sh: unknown step '$1' (steps: ${all_steps[*]})" >&2; exit 2 ;;
  esac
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
for step in "${steps[@]}"; do run_step "$step"; done
rewrite_tables
echo "run_all.sh: wrote docs/benchmarks/*.csv, the tables of docs/benchmarks.md and README.md's headline" >&2
