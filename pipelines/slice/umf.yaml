# Minimum fluidization of the slice's bed (issue 11): no vibration, the bed pressure drop
# (pressure_drop.bed, z = 47-158 mm) against the inlet velocity. One run per velocity, each
# continuing the last (`vibrobed run --resume` with the next velocity), as the velocity steps up in
# an experiment; python/vibrobed/umf.py drives it and draws the curve:
#   PYTHONPATH=python python3 -m vibrobed.umf ramp pipelines/slice/umf.yaml -o results/slice_umf
#   PYTHONPATH=python python3 -m vibrobed.umf curve results/slice_umf --plot umf.png
# Levels: U = 0.05, 0.10, 0.15, 0.20 m/s held 10 ms (a fixed bed only needs the gas to settle),
# 0.25, 0.30, 0.35 m/s held 60 ms (the lifted bed must dilate); each averaged over its last half
# (45 ms of the long holds). The mean over the bed's weight per area gives the curve (plateau = 1,
# Umf where Ergun's fixed-bed branch meets the plateau).
# The distributor is a porous zone (../methods/porous_distributor.yaml) with the voidage, Sauter
# diameter and extent that the column's poured layer gave it (../column/packings/distributor.h5,
# the same pour at 30 mm width: eps_d = 0.4261, d = 0.49 mm, z = 16.99-45.58 mm), so the curve
# needs only the bed's pour; the bed's drop is what the curve measures, and the zone sits below
# the plate (README "The distributor as a porous zone": 3 % on the distributor's drop when
# fluidized).
extend: [scene.yaml, ../methods/method3.yaml, ../methods/porous_distributor.yaml]
run: {end_time: 0.3, output_dir: results/slice_umf, checkpoint: {every: 0.05, keep: 2}}
components:
  distributor: {file: ~, stand_in: ~, voidage: 0.4261, diameter: 4.9e-4, z_range: [0.0169876, 0.0455778]}
  shaker: {amplitude: 0.0}
  frames: {every: 0.1}
  fields: {every: 0.3}
