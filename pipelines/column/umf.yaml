# Minimum fluidization of the column's bed: no vibration, the bed pressure drop
# (pressure_drop.bed, z = 47-158 mm) against the inlet velocity, stepped as in ../slice/umf.yaml
# (python/vibrobed/umf.py drives it and draws the curve):
#   PYTHONPATH=python python3 -m vibrobed.umf ramp pipelines/column/umf.yaml -o results/column_umf
#   PYTHONPATH=python python3 -m vibrobed.umf curve results/column_umf --plot umf.png
extend: [scene.yaml, ../methods/method3.yaml]
run: {end_time: 0.3, output_dir: results/column_umf, checkpoint: {every: 0.05, keep: 2}}
components:
  shaker: {amplitude: 0.0}
  frames: {every: 0.05}
  fields: {every: 0.3}
