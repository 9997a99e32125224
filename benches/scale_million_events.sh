#!/usr/bin/env bash
# Scale check of issue 18 (item 4, statistics part): time and peak memory of the `logistic` and
# `velocity_logistic` steps, bootstraps included, on one species with 1,000,000 buckling events.
#
# Copies workflow.yaml and data/ into a temporary directory, replaces O. lutea's buckling.csv
# there by EVENTS events written by benches/million_events.py (the generator's model, without
# the contour simulation that makes `buckle synthesize` need > 8 GB at this size), drops that
# file's checksum from the copied manifest, and runs the steps under `/usr/bin/time -v` with an
# empty cache. Nothing is written to the repository; the temporary copy is removed afterwards.
#
# Usage: benches/scale_million_events.sh [BUCKLE_BINARY] [EVENTS] [STEPS...]
#   default binary $CARGO_TARGET_DIR/release/buckle (or target/release/buckle), 1000000 events,
#   steps `logistic velocity_logistic`; STEPS `all` runs the whole workflow (every panel and the
#   report, at --jobs 2) and prints the report's size.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bin=${1:-${CARGO_TARGET_DIR:-$repo/target}/release/buckle}
events=${2:-1000000}
shift $(( $# > 2 ? 2 : $# ))
steps=("$@")
[ ${#steps[@]} -gt 0 ] || steps=(logistic velocity_logistic)
[ "${steps[*]}" != all ] || steps=(--jobs 2)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$repo/workflow.yaml" "$tmp/"
cp -r "$repo/data" "$tmp/data"
python3 "$repo/benches/million_events.py" "$tmp/data/oscillatoria_lutea/buckling.csv" "$events"
sed -i '/oscillatoria_lutea\/buckling.csv:/d' "$tmp/data/manifest.yaml"
echo "buckling.csv rows: $(( $(wc -l < "$tmp/data/oscillatoria_lutea/buckling.csv") - 1 ))"
cd "$tmp"
/usr/bin/time -v "$bin" run "${steps[@]}" 2> time.log > /dev/null || { grep -v "^\s" time.log; exit 1; }
grep -E '^buckle:' time.log | tail -n 8
grep -E 'Elapsed \(wall clock\)|Maximum resident set size|User time|System time' time.log
[ ! -f reports/index.html ] || echo "reports/index.html: $(du -h reports/index.html | cut -f1)"
