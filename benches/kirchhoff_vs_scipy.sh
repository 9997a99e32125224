#!/usr/bin/env bash
# The forced 30-Γ Kirchhoff library, whole process: `buckle run kirchhoff_sweep --force
# kirchhoff_sweep` against SciPy's BDF on the same n = 64 discretisation
# (benches/scipy/kirchhoff_bdf.py), side by side, alternating, median of 11 each (issue 16).
# Usage: benches/kirchhoff_vs_scipy.sh [path/to/buckle] [path/to/python-with-scipy]
set -euo pipefail
buckle=${1:-target/release/buckle}
python=${2:-python3}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
"$buckle" run kirchhoff_sweep --quiet
"$python" - "$buckle" "$python" <<'PY'
import statistics, subprocess, sys, time
buckle, python = sys.argv[1], sys.argv[2]
runs = {
    "buckle": [buckle, "run", "kirchhoff_sweep", "--force", "kirchhoff_sweep", "--quiet"],
    "scipy": [python, "benches/scipy/kirchhoff_bdf.py"],
}
times = {k: [] for k in runs}
for _ in range(11):
    for name, cmd in runs.items():
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times[name].append(time.perf_counter() - t)
med = {k: statistics.median(v) for k, v in times.items()}
for k in runs:
    print(f"{k:7s} median {med[k] * 1e3:8.1f} ms  (fastest {min(times[k]) * 1e3:.1f} ms)")
print(f"ratio: {med['scipy'] / med['buckle']:.0f}x (medians, whole processes)")
PY
