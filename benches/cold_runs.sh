#!/usr/bin/env bash
# Cold `buckle run --jobs 2` of the paper workflow, each into a fresh cache, alternating between
# binaries so that a machine's drift falls on all of them alike (issue 16: this VM's speed moves
# by 20–30 % within minutes). Prints each run's wall and CPU time, then each binary's median.
# Usage: benches/cold_runs.sh ROUNDS path/to/buckle [path/to/other-buckle ...]
set -euo pipefail
rounds=$1; shift
root=$(cd "$(dirname "$0")/.." && pwd)
cache=$(mktemp -d)
times=$(mktemp)
trap 'rm -rf "$cache" "$times"' EXIT
for r in $(seq 1 "$rounds"); do
  order=("$@")
  if (( r % 2 == 0 )); then order=($(printf '%s\n' "$@" | tac)); fi
  for bin in "${order[@]}"; do
    rm -rf "$cache/c"
    t=$( { cd "$root" && /usr/bin/time -f '%e %U %S' "$bin" run --cache-dir "$cache/c" --jobs 2 --quiet >/dev/null; } 2>&1 | tail -1)
    echo "$bin $t" | tee -a "$times" | awk '{printf "%s: %.2f s wall, %.1f s CPU\n", $1, $2, $3 + $4}'
  done
done
for bin in "$@"; do
  grep -F "$bin " "$times" | awk '{print $2}' | sort -n |
    awk -v b="$bin" '{v[NR]=$1} END {m = NR % 2 ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2;
      printf "%s: median %.2f s of %d, fastest %.2f s\n", b, m, NR, v[1]}'
done
