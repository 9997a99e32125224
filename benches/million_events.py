#!/usr/bin/env python3
"""Writes a buckling.csv with N events (default 1,000,000) for the scale check of issue 18.

The events follow the synthetic generator's model for O. lutea (data/synthetic.yaml): filament
lengths log-normal (median 185 µm, log sd 0.55, clipped to 40–600 µm, 0.1 µm resolution), each
filament observed again with probability 0.45 up to 8 times, a velocity per event uniform in
1.0–2.4 µm/s (3 decimals), and buckling with p = sig((L − L_c(v))/ΔL_c), L_c(v) = 161 µm ·
(v/1.7)^(−1/3), ΔL_c = 35 µm. Only the standard library is used; the output is deterministic
for a seed. (`buckle synthesize` with `events: 1000000` also simulates contours and needs
more than 8 GB, so the scale check writes the events directly.)

An existing OUT.csv keeps its rows (so contours.csv still finds its events) and is topped up
to N events; new events and filaments get ids (g…, gf…) that cannot collide with the old.

Usage: million_events.py OUT.csv [N] [SEED]
"""

import math
import random
import sys

out = sys.argv[1]
n_events = int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000
rng = random.Random(int(sys.argv[3]) if len(sys.argv) > 3 else 1)

header = "event,filament,length_um,velocity_um_s,buckled,obstacle\n"
try:
    with open(out) as f:
        kept = [line for line in f.readlines()[1:] if line.strip()]
except FileNotFoundError:
    kept = []

with open(out, "w") as f:
    f.write(header)
    f.writelines(kept)
    event = len(kept)
    filament = 0
    while event < n_events:
        filament += 1
        length = min(600.0, max(40.0, 185.0 * math.exp(0.55 * rng.gauss(0.0, 1.0))))
        length = round(length, 1)
        observations = 1
        while observations < 8 and rng.random() < 0.45:
            observations += 1
        for _ in range(observations):
            if event >= n_events:
                break
            event += 1
            v = round(rng.uniform(1.0, 2.4), 3)
            lc = 161.0 * (v / 1.7) ** (-1.0 / 3.0)
            p = 1.0 / (1.0 + math.exp(-(length - lc) / 35.0))
            buckled = 1 if rng.random() < p else 0
            obstacle = "v_trap_90deg_20um" if rng.random() < 0.5 else "v_trap_90deg_40um"
            f.write(f"g{event:07d},gf{filament:07d},{length:.1f},{v:.3f},{buckled},{obstacle}\n")
print(f"wrote {event} events ({len(kept)} kept, {filament} new filaments) to {out}")
