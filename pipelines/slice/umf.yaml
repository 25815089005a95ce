# Minimum fluidization of the slice's bed (issue 11): no vibration, the bed pressure drop
# (pressure_drop.bed, z = 47-158 mm) against the inlet velocity. One run per velocity, each
# continuing the last (a ramp, as in the Umf verification test):
#   vibrobed run pipelines/slice/umf.yaml -o results/slice_umf --set components.inlet.superficial_velocity=0.05
#   vibrobed run --resume results/slice_umf --set components.inlet.superficial_velocity=0.10 --set run.end_time=0.6
#   ... up to 0.35 m/s; the mean of pressure_drop.bed over the last half of each hold, over the
#   bed's weight per area, gives the curve (plateau = 1, Umf where the Ergun branch meets it).
extend: [scene.yaml, ../methods/method3.yaml]
run: {end_time: 0.3, output_dir: results/slice_umf, checkpoint: {every: 0.1, keep: 2}}
components:
  shaker: {amplitude: 0.0}
  frames: {every: 0.1}
  fields: {every: 0.3}
