#!/usr/bin/env bash
# Warm no-op: `buckle run` on the paper workflow (all cached) against `snakemake -n` on a chain
# of as many rules as the workflow has instances, all outputs existing, side by side, best of 5
# each (issue 16).
# Usage: benches/noop_vs_snakemake.sh [path/to/buckle] [path/to/snakemake]
set -euo pipefail
buckle=${1:-target/release/buckle}
snakemake=${2:-snakemake}
root=$(cd "$(dirname "$0")/.." && pwd)
chain=$(mktemp -d)
trap 'rm -rf "$chain"' EXIT
(cd "$root" && "$buckle" run >/dev/null 2>&1)
# as many rules as the paper workflow has instances (steps per species counted per species)
n=$(cd "$root" && "$buckle" run 2>&1 | sed -n 's/.* \([0-9]*\) cached.*/\1/p' | tail -1)
{
  echo "rule all:"; echo "    input: 's$((n - 1)).txt'"
  echo "rule s0:"; echo "    output: 's0.txt'"; echo "    shell: 'echo 0 > {output}'"
  for i in $(seq 1 $((n - 1))); do
    echo "rule s$i:"; echo "    input: 's$((i - 1)).txt'"; echo "    output: 's$i.txt'"
    echo "    shell: 'cat {input} > {output}'"
  done
} > "$chain/Snakefile"
(cd "$chain" && "$snakemake" -c1 -q >/dev/null 2>&1)
best() { # best wall time (s) of 5 runs of "$@" in $PWD, and the peak RSS (KB) of one more
  local b=999 t0 t1 t
  for _ in 1 2 3 4 5; do
    t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N)
    t=$(awk "BEGIN{print $t1 - $t0}")
    if awk "BEGIN{exit !($t < $b)}"; then b=$t; fi
  done
  local m
  /usr/bin/time -o "$chain/rss" -f "%M" "$@" >/dev/null 2>&1
  m=$(tail -1 "$chain/rss")
  echo "$b $m"
}
read -r bt bm < <(cd "$root" && best "$buckle" run)
read -r st sm < <(cd "$chain" && best "$snakemake" -n -c1)
echo "steps: $n (buckle: the paper workflow; snakemake: a chain of $n rules)"
echo "buckle run (no-op):  ${bt} s, peak RSS ${bm} KB"
echo "snakemake -n:        ${st} s, peak RSS ${sm} KB"
awk "BEGIN{printf \"ratio: %.1fx\n\", $st / ($bt > 0 ? $bt : 0.005)}"
