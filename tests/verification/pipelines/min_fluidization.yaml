# Minimum fluidization of the paper's particles (Guo et al. 2024, section 2.2: Umf = 0.22 m/s) as
# a pipeline: the bed of tests/verification/test_minimum_fluidization.cpp (which explains every
# choice below) run by the real scheduler. A 4 x 4 mm column (2 x 2 cells of 2 mm, free-slip gas
# walls, frictionless DEM side walls), 50 mm high: a 2 mm plenum, a 2 mm layer of 284 fixed
# distributor particles (d = 0.49 mm; min_fluidization_distributor.csv, from
# make_min_fluidization_distributor.py), the DEM-only plate at z = 4 mm and a 12 mm bed of about
# 1768 particles (d 0.4-0.6 mm, voidage about 0.40; min_fluidization_bed.csv, poured by
# min_fluidization_pour.yaml). Explicit coupling with Gidaspow drag, DEM step 1e-5 s, gas step
# 1e-4 s, the paper's contact values between particles.
#
# tests/verification/test_coupling_pipelines.cpp (CouplingPipeline.MinimumFluidization) runs it
# once per superficial velocity U = 0.05 ... 0.35 m/s, each from the packed bed:
#   vibrobed run tests/verification/pipelines/min_fluidization.yaml -o DIR \
#     --set components.inlet.superficial_velocity=U --set run.end_time=T
# and once per U without the bed (--set components.bed=~ --set components.dem.groups=[distributor])
# for the distributor's own pressure drop, which it subtracts from probe 'dp' (the horizontally
# averaged pressure of the bottom cell minus that of the top cell).
run: {end_time: 0.008, output_dir: results/min_fluidization, progress_interval: 100.0, threads: 1,
      checkpoint: {every: -1.0}}
components:
  gravity: {type: gravity/constant}
  inlet: {type: inlet/velocity, superficial_velocity: 0.05}
  # Side walls and lid: frictionless (a 4 mm column's walls must not carry the bed, Janssen).
  box: {type: walls/box, x: [0.0, 0.004], y: [0.0, 0.004], top: 0.05, material: wall}
  plate: {type: walls/plate, z: 0.004, material: glass}
  distributor: {type: distributor/packed, material: glass, file: min_fluidization_distributor.csv}
  bed: {type: particles/group, material: glass, file: min_fluidization_bed.csv}
  dem:
    type: particles/dem
    dt: 1.0e-5
    groups: [bed, distributor]
    walls: [box, plate]
    separating_wall: plate
    fluid_forces: fluid_forces
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.004, 0.004, 0.05]}
    materials:
      glass: {density: 2500.0, youngs_modulus: 1.0e6, poisson_ratio: 0.22, restitution_normal: 0.9,
              restitution_tangential: 0.9, friction: 0.35}
      wall: {density: 2500.0, youngs_modulus: 1.0e6, poisson_ratio: 0.22, restitution_normal: 0.9,
             restitution_tangential: 0.9, friction: 0.0}
    pairs:
      - {materials: [glass, wall], restitution_normal: 0.9, restitution_tangential: 0.9, friction: 0.0}
  coupling: {type: coupling/cfd_dem, dt: 1.0e-4, drag_law: gidaspow}
  gas:
    type: gas/vans
    dt: 1.0e-4
    grid: {lo: [0.0, 0.0, 0.0], hi: [0.004, 0.004, 0.05], cells: [2, 2, 25], cell_size: 0.002}
    x_walls: free_slip
    y_walls: free_slip
    inlet: inlet
    void_fraction: void_fraction
    exchange: interphase_exchange
  # Between the centres of the bottom (plenum) and top cells: the whole column.
  dp: {type: probe/pressure_drop, every: 1.0e-4, spans: {column: [0.001, 0.049]}}
