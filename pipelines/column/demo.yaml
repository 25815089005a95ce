# README command 1: a bed at the paper's 10 mm depth that fluidizes and bubbles, in minutes.
# The column (scene.yaml: 30 x 10 mm, 66,667 beads, 24 mm fill, U = 0.30 m/s, 5 Hz) under
# Method 4 (A = 4.5 mm: plate, distributor and side walls move with the shaker) for two
# vibration periods, with the distributor as a porous zone (../methods/porous_distributor.yaml)
# so that the run holds the bed's beads only. In the first period the bed lifts as one slug
# across the width; in the second a bubble 15-20 mm wide rises along a wall
# (docs/validation/slice.md, "The column vibrated").
extend: [scene.yaml, ../methods/method4.yaml, ../methods/porous_distributor.yaml]
run: {end_time: 0.4, output_dir: results/demo}
