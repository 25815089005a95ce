# The mini scene without its gas, shaken as Method 2 shakes it: the distributor's 2616 prescribed
# particles move with the shaker and carry the 4356-particle bed (tests/cli/mpi_dem_ranks.sh).
# Over ranks it exercises what the small box does not: prescribed particles on every rank, walls
# and floor contacts, and slabs whose cuts follow the particles.
extend: [../../../pipelines/mini/scene.yaml, ../../../pipelines/methods/method2.yaml]
run: {end_time: 0.01, output_dir: results/dem_ranks_distributor, progress_interval: 100}
components:
  inlet: ~
  coupling: ~
  gas: ~
  frames: ~
  fields: ~
  dem: {fluid_forces: ~}
  monitors:
    every: 0.001
    quantities:
      gas_mass: ~
      com_z: {particles: particles, reduce: centre_of_mass, component: z}
      rms_v: {particles: particles, reduce: rms_velocity}
  laws: {vector_laws: [gravity]}
  snap: {type: probe/particle_snapshot, every: 0.005}
