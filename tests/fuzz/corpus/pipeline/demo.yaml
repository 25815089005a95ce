# A ball on a plate vibrating at f = 5 Hz, A = 20 mm (Gamma = A w^2 / g = 2.0): the bouncing-ball
# map of a vibrated granular layer. Runs in about a second.
description: bouncing ball on a vibrating plate (framework demo)
run:
  end_time: 4.0
  output_dir: results/bouncing_ball
  progress_interval: 1.0
components:
  shaker:
    type: motion/shaker
    amplitude: 0.02      # m
    frequency: 5.0       # Hz
  gravity:
    type: gravity/constant
    acceleration: [0.0, 0.0, -9.81]
  ball:
    type: demo/bouncing_ball
    dt: 1.0e-5
    plate_motion: shaker
    restitution: 0.5
    initial_height: 0.05
  monitor:
    type: probe/scalar_series
    every: 1.0e-3
    quantities:
      height: {data: ball.height, units: m}
      velocity: {data: ball.velocity, units: m/s}
      impacts: {data: ball.impacts, units: "1"}
