# A slice of the paper's case that runs on a workstation (issue 11): the reference case
# (../paper/scene.yaml, docs/CASE.md) cut to half its width, 100 x 10 x 160 mm on the same 2 mm
# grid (50 x 5 x 80 cells), with everything else as in the paper: the 10 mm depth, the plenum
# (0-17 mm), the virtual distributor (17-47 mm, d = 0.49 mm), the plate at 47 mm, a 60 mm fill of
# the paper's size distribution, U = 0.30 m/s, f = 5 Hz, the case files' tangential damping and
# square-filter interpolation. The paper's rows hold 3-4 bubbles across 200 mm (50-65 mm apart),
# so this slice holds one or two per row; the paper (section 1) notes that the pattern keeps its
# size as the width changes.
# Departures from the paper, both for speed: the DEM step is 1e-5 s (README "Speed against
# error": 0.07 % restitution error pair-particle, 0.14 % particle-wall), and the run is 4 s with
# CC over t = 2-4 s (two segments), not 8 s.
# The packings come from pour_distributor.yaml and pour_bed.yaml. The bed's is committed
# (packings/bed.h5: pour_bed.yaml's results/slice_pour_bed/bed.h5 with friction 0.3, 533,336 beads,
# Umf = 0.228 m/s, plateau 1.018; stored as float32, 7 MB: positions to 7.5 nm, against overlaps of about a
# micrometre); the distributor's is not yet (run pour_distributor.yaml first: about an hour; the
# porous zone needs none: umf.yaml, method*_porous.yaml).
extend: ../paper/scene.yaml
run:
  end_time: 4.0
  output_dir: results/slice
  progress_interval: 60.0
  checkpoint: {every: 0.02, keep: 3}
components:
  box: {x: [0.0, 0.1]}
  distributor:
    file: ../../results/slice_pour_distributor/distributor.h5
    stand_in: {lo: [0.0, 0.0, 0.0172], hi: [0.1, 0.01, 0.0465], diameter: {mean: 4.9e-4}, count: 2000}
  bed:
    file: packings/bed.h5
    stand_in: {lo: [0.0, 0.0, 0.048], hi: [0.1, 0.01, 0.108], diameter: {mean: 5.0e-4, sd: 3.0e-5, min: 4.0e-4, max: 6.0e-4},
               count: 2000}
  dem:
    dt: 1.0e-5
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.1, 0.01, 0.16]}
  gas:
    grid: {hi: [0.1, 0.01, 0.16], cells: [50, 5, 80]}
  points:
    points:
      bottom: [0.05, 0.005, 0.002]
      top: [0.05, 0.005, 0.158]
