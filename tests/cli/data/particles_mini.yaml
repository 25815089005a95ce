# Method 4 on the mini scene for 4 ms with every particle output (tests/cli/particle_reductions.sh
# and particle_snapshot.sh): full snapshots with angular velocity, fluid force, contact counts and
# the LAMMPS dump; a filtered snapshot (free particles in the upper bed, every third id); and the
# particle reductions of probe/scalar_series beside the DEM's own bed kinetic energy.
extend: ../../../pipelines/mini/method4.yaml
run: {end_time: 0.004, output_dir: results/particles_mini}
components:
  frames: ~
  fields: ~
  monitors: {every: 0.001}
  laws: {every: 0.001}
  snap:
    type: probe/particle_snapshot
    every: 0.001
    angular_velocity: true
    fluid_forces: fluid_forces
    contacts: particles.contacts
    lammps_dump: true
  distributor_half:
    type: probe/particle_snapshot
    every: 0.002
    file: distributor_half
    kind: prescribed
    stride: 2
  upper:
    type: probe/particle_snapshot
    every: 0.002
    file: upper
    kind: free
    region: {lo: [0.0, 0.0, 0.012], hi: [0.02, 0.004, 0.04]}
    stride: 3
  reductions:
    type: probe/scalar_series
    every: 0.001
    quantities:
      dem_kinetic_energy: {data: particles.kinetic_energy, units: J}
      kinetic_energy: {particles: particles, reduce: kinetic_energy, kind: free}
      free_count: {particles: particles, reduce: count, kind: free}
      all_count: {particles: particles, reduce: count}
      com_z: {particles: particles, reduce: centre_of_mass, component: z, kind: free}
      com_x_distributor: {particles: particles, reduce: centre_of_mass, component: x, kind: prescribed}
      mean_vz: {particles: particles, reduce: mean_velocity, component: z, kind: free}
      rms_v: {particles: particles, reduce: rms_velocity, kind: free}
      rms_vx: {particles: particles, reduce: rms_velocity, component: x, kind: free}
      temperature: {particles: particles, reduce: granular_temperature, kind: free}
      temperature_z: {particles: particles, reduce: granular_temperature, component: z, kind: free}
      height_p50: {particles: particles, reduce: height_percentile, percentile: 50, kind: free}
      height_p95: {particles: particles, reduce: height_percentile, percentile: 95, kind: free}
      upper_count: {particles: particles, reduce: count, kind: free, region: {lo: [0.0, 0.0, 0.012], hi: [0.02, 0.004, 0.04]}}
      upper_ke: {particles: particles, reduce: kinetic_energy, kind: free, region: {lo: [0.0, 0.0, 0.012], hi: [0.02, 0.004, 0.04]}}
      upper_com_z: {particles: particles, reduce: centre_of_mass, component: z, region: {lo: [0.0, 0.0, 0.012], hi: [0.02, 0.004, 0.04]}}
