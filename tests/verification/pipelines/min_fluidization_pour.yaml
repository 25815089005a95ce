# Makes the packed bed of min_fluidization.yaml (bed.csv beside this file): the bed of
# tests/verification/test_minimum_fluidization.cpp poured by the DEM. 1950 particles of the
# paper's size distribution (normal, mean 0.5 mm, sd 0.03 mm, truncated to 0.4-0.6 mm; docs/CASE.md)
# on a loose lattice up to 44 mm, poured for 0.12 s onto the plate at z = 4 mm of a 4 x 4 mm
# column; the settled bed is cut at z = 16 mm (a cell face; particles with centres above are
# left out), leaving about 1768 particles 12 mm deep. Frictionless and with restitution 0.3 (it
# only has to settle, and frictionless it packs randomly and closely, voidage about 0.40), step
# 2e-5 s (0.38 of the Rayleigh time), as the hand-written test pours it.
# Regenerate (one thread: the DEM is bitwise repeatable per thread count):
#   OMP_NUM_THREADS=1 build/vibrobed run tests/verification/pipelines/min_fluidization_pour.yaml \
#     -o results/min_fluidization_pour --overwrite
#   cp results/min_fluidization_pour/bed.csv tests/verification/pipelines/min_fluidization_bed.csv
run: {end_time: 0.12, output_dir: results/min_fluidization_pour, progress_interval: 10.0, threads: 1}
components:
  gravity: {type: gravity/constant}
  box: {type: walls/box, x: [0.0, 0.004], y: [0.0, 0.004], floor: 0.004, top: 0.045, material: glass}
  bed:
    type: particles/group
    material: glass
    generate:
      lo: [0.0, 0.0, 0.004]
      hi: [0.004, 0.004, 0.044]
      diameter: {mean: 0.5e-3, sd: 0.03e-3, min: 0.4e-3, max: 0.6e-3}
      count: 1950
      seed: 21
  dem:
    type: particles/dem
    dt: 2.0e-5
    allow_large_dt: true
    groups: [bed]
    walls: [box]
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.004, 0.004, 0.045]}
    materials:
      glass: {density: 2500.0, youngs_modulus: 1.0e6, poisson_ratio: 0.22, restitution_normal: 0.3,
              restitution_tangential: 0.3, friction: 0.0}
  state:
    type: probe/scalar_series
    every: 0.01
    quantities:
      kinetic_energy: {data: particles.kinetic_energy, units: J}
      bed_height: {data: particles.bed_height, units: m}
  save: {type: probe/packing_writer, every: 0.12, file: bed.csv, z_range: [0.0, 0.016]}
