# Two probes on a bouncing ball, 0.05 s: used by the command-line tests.
run:
  end_time: 0.05
  progress_interval: 0.01
components:
  shaker: {type: motion/shaker, amplitude: 0.002, frequency: 5.0}
  gravity: {type: gravity/constant}
  ball: {type: demo/bouncing_ball, dt: 1.0e-5, plate_motion: shaker, initial_height: 0.003}
  pattern: {type: test/grid_pattern, dt: 0.01}
  monitor:
    type: probe/scalar_series
    every: 0.001
    quantities:
      height: {data: ball.height, units: m}
  fields: {type: probe/field_snapshot, every: 0.01, fields: [pattern]}
