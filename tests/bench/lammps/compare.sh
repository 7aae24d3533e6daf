#!/bin/bash
# Times PillarLab's plain step and LAMMPS (Debian's `lammps` package, gran/hooke/history, one MPI
# rank) on the same pillar states, in one run, and prints ns per particle-step and their ratio.
# Usage: tests/bench/lammps/compare.sh [BUILD_DIR] [N list, default 1000,16000] [steps, default 10000]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build="${1:-$here/../../../build}"
sizes="${2:-1000,16000}"
steps="${3:-10000}"
command -v lmp > /dev/null || { echo "needs LAMMPS: apt-get install lammps" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# PillarLab with LAMMPS's lever arm; it also writes the states it times from.
"$build/tests/bench/bench_engine" --n "$sizes" --steps "$steps" --lever radius --lammps-data "$work" --timed-speedup 1 \
  --packings "${PACKINGS:-bench-packings}" > "$work/pillarlab.csv"
echo "n,pillarlab_ns_per_grain_step,lammps_ns_per_particle_step,lammps_over_pillarlab"
tail -n +2 "$work/pillarlab.csv" | while IFS=, read -r n ns _rest; do
  data="$work/pillar_$n.data"
  read -r yb yt < <(head -1 "$data" | sed -E 's/.*y = ([^ ]+) \(bottom\) and ([^ ]+) \(top\).*/\1 \2/')
  (cd "$work" && lmp -log none -screen "lammps_$n.txt" -in "$here/in.pillar" -var data "$data" \
     -var steps "$steps" -var dt 1e-5 -var kn 1e4 -var mu 0.2 -var v 8.46667e-05 \
     -var ybottom "$yb" -var ytop "$yt" > /dev/null)
  loop=$(grep -m1 "^Loop time of" "$work/lammps_$n.txt" | awk '{print $4}')
  lammps_ns=$(awk -v t="$loop" -v s="$steps" -v n="$n" 'BEGIN {printf "%.2f", 1e9 * t / (s * n)}')
  ratio=$(awk -v a="$lammps_ns" -v b="$ns" 'BEGIN {printf "%.2f", a / b}')
  echo "$n,$ns,$lammps_ns,$ratio"
done
