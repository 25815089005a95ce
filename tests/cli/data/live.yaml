# A run that lasts about 4 s of wall time (test/wall_pause), to be read while it writes
# (tests/cli/live_reading.sh). Every output has an analytic reference: the shaker law, and
# test/grid_pattern's field f = sin(100 x) cos(100 z) exp(-t) (so also its y-average).
run:
  end_time: 2.0
  progress_interval: 0.5
  checkpoint: {every: -1}
components:
  shaker: {type: motion/shaker, amplitude: 0.002, frequency: 5.0}
  gravity: {type: gravity/constant}
  ball: {type: demo/bouncing_ball, dt: 1.0e-5, plate_motion: shaker, initial_height: 0.003}
  laws: {type: probe/law_series, every: 0.001, motion_laws: [shaker]}
  pattern: {type: test/grid_pattern, dt: 0.01, writes: eps, cells: [20, 3, 16]}
  map: {type: probe/void_fraction_map, every: 0.01, field: eps, png: false}
  fields: {type: probe/field_snapshot, every: 0.02, fields: [eps]}
  pause: {type: test/wall_pause, every: 0.02, seconds: 0.04}
