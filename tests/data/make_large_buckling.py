#!/usr/bin/env python3
"""Write a large, valid buckling.csv for the scale measurements of issue 18 (never committed).

Usage: python3 tests/data/make_large_buckling.py DATA_DIR [SPECIES] [ROWS]
Replaces DATA_DIR/SPECIES/buckling.csv (default oscillatoria_lutea, 1,000,000 rows) with
deterministic collisions: four events per filament, lengths 50-450 um, buckled above a
velocity-dependent critical length, obstacles as in the committed data. Drops the species'
contours.csv (its events would no longer exist); run `buckle data pin` afterwards.

Measured as: /usr/bin/time -v target/release/buckle plan   (in the project folder)
"""
import os
import sys

data = sys.argv[1]
species = sys.argv[2] if len(sys.argv) > 2 else "oscillatoria_lutea"
rows = int(sys.argv[3]) if len(sys.argv) > 3 else 1_000_000
folder = os.path.join(data, species)
with open(os.path.join(folder, "buckling.csv"), "w") as out:
    out.write("event,filament,length_um,velocity_um_s,buckled,obstacle\n")
    for i in range(rows):
        length = 50.0 + (i * 37 % 4000) / 10.0
        velocity = 1.0 + (i * 13 % 200) / 100.0
        buckled = 1 if length > 150.0 * velocity ** (-1.0 / 3.0) + (i % 7) * 10 else 0
        obstacle = "v_trap_90deg_20um" if i % 2 else "v_trap_90deg_40um"
        out.write(f"e{i:07d},f{i // 4:06d},{length:.1f},{velocity:.3f},{buckled},{obstacle}\n")
contours = os.path.join(folder, "contours.csv")
if os.path.exists(contours):
    os.remove(contours)
