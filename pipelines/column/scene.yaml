# The column: a bed that fluidizes and bubbles in minutes (issue 11, the demo). The slice
# (../slice/scene.yaml: the paper's case at half its width) cut to 30 x 10 x 160 mm on the same
# 2 mm grid (15 x 5 x 80 cells), with a 24 mm fill (66,667 particles) instead of 60 mm; the
# paper's 10 mm depth, plenum (0-17 mm), virtual distributor (17-47 mm, 79,902 particles of
# d = 0.49 mm), plate at 47 mm, size distribution, U = 0.30 m/s (1.4 Umf), f = 5 Hz, the case
# files' tangential damping and square-filter interpolation. Far too narrow for the paper's rows
# of bubbles (they are 50-65 mm apart): it shows single bubbles rising through a vibrated bed.
# The packings (packings/*.h5) come from pour_distributor.yaml and pour_bed.yaml.
extend: ../slice/scene.yaml
run:
  end_time: 0.6             # three vibration periods at 5 Hz
  output_dir: results/column
  progress_interval: 10.0
  checkpoint: {every: 0.1, keep: 2}
components:
  box: {x: [0.0, 0.03]}
  distributor:
    file: packings/distributor.h5
    stand_in: {lo: [0.0, 0.0, 0.0172], hi: [0.03, 0.01, 0.0465], diameter: {mean: 4.9e-4}, count: 2000}
  bed:
    file: packings/bed.h5
    stand_in: {lo: [0.0, 0.0, 0.048], hi: [0.03, 0.01, 0.073], diameter: {mean: 5.0e-4, sd: 3.0e-5, min: 4.0e-4, max: 6.0e-4},
               count: 2000}
  dem:
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.03, 0.01, 0.16]}
  gas:
    grid: {hi: [0.03, 0.01, 0.16], cells: [15, 5, 80]}
  points:
    points:
      bottom: [0.015, 0.005, 0.002]
      top: [0.015, 0.005, 0.158]
