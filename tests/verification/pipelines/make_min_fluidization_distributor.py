#!/usr/bin/env python3
"""Writes min_fluidization_distributor.csv: the fixed distributor layer under the plate of
min_fluidization.yaml, as tests/verification/test_minimum_fluidization.cpp builds it: 71
particles of d = 0.49 mm per 2 mm cell of the 2 x 2-cell cross-section (solids 0.547, eps 0.453,
the reference case's number density), uniformly at random in x and y within their cell and in
z in [2.25, 3.75] mm, 0.25 mm inside the layer z = 2-4 mm so the 0.5 mm filter deposits them all
in it. They are prescribed (fixed) particles: overlaps between them do not matter.
Run from this folder:  python3 make_min_fluidization_distributor.py
"""
import random

rng = random.Random(9)
cell, plate = 2e-3, 4e-3
rows = []
for j in range(2):
    for i in range(2):
        for _ in range(71):
            x = (i + rng.random()) * cell
            y = (j + rng.random()) * cell
            z = plate - cell + 0.25e-3 + 1.5e-3 * rng.random()
            rows.append(f"{x!r},{y!r},{z!r},0.00049,1")
with open("min_fluidization_distributor.csv", "w") as f:
    f.write("x,y,z,d,kind\n" + "\n".join(rows) + "\n")
