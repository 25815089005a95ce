# A DEM-only run small enough for any rank count (tests/cli/mpi_dem_ranks.sh): 300 glass beads,
# d = 0.5 mm, poured into a 6 x 3 mm box whose floor vibrates, for 1000 DEM steps. The probes are
# the DEM's own scalars, reductions of the particle set, particle snapshots and the final packing.
run: {end_time: 0.01, output_dir: results/dem_ranks, progress_interval: 100, checkpoint: {every: 0.004}}
components:
  shaker: {type: motion/shaker, amplitude: 0.0005, frequency: 50.0}
  gravity: {type: gravity/constant}
  box: {type: walls/box, x: [0, 0.006], y: [0, 0.003], floor: 0.0, material: glass, floor_motion: shaker}
  bed:
    type: particles/group
    material: glass
    generate: {lo: [0, 0, 0.0002], hi: [0.006, 0.003, 0.008], diameter: {mean: 5.0e-4, sd: 2.0e-5, min: 4.6e-4, max: 5.4e-4}, count: 300, seed: 7}
  dem:
    type: particles/dem
    dt: 1.0e-5
    groups: [bed]
    walls: [box]
    domain: {lo: [0, 0, -0.002], hi: [0.006, 0.003, 0.012]}
    materials:
      glass: {youngs_modulus: 1.0e6, poisson_ratio: 0.22, friction: 0.35}
  state:
    type: probe/scalar_series
    every: 2.0e-4
    quantities:
      kinetic_energy: {data: particles.kinetic_energy, units: J}
      bed_height: {data: particles.bed_height, units: m}
      com_z: {particles: particles, reduce: centre_of_mass, component: z}
      rms_v: {particles: particles, reduce: rms_velocity}
      height_p90: {particles: particles, reduce: height_percentile, percentile: 90}
  laws: {type: probe/law_series, every: 4.0e-4, motion_laws: [shaker]}
  snap: {type: probe/particle_snapshot, every: 0.002, lammps_dump: true}
  final: {type: probe/packing_writer, every: 0.01, file: final.csv}
