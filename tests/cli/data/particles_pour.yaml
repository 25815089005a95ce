# The pour of pour.yaml for 40 ms with particle snapshots every 5 ms (tests/cli/particle_snapshot.sh):
# all particles with angular velocity, contact counts and the LAMMPS dump, and a filtered set
# (the free particles low in the box, every other id) in a second file.
extend: pour.yaml
run: {end_time: 0.04}
components:
  save: ~
  snap:
    type: probe/particle_snapshot
    every: 0.005
    angular_velocity: true
    contacts: particles.contacts
    lammps_dump: true
  low:
    type: probe/particle_snapshot
    every: 0.005
    file: low
    kind: free
    region: {lo: [0.0, 0.0, 0.0], hi: [0.006, 0.005, 0.003]}
    stride: 2
    lammps_dump: true
  # The top of the lattice the beads start from, which they leave as they fall: the later snapshots
  # select nobody (kept in the .h5, left out of the .xmf).
  high:
    type: probe/particle_snapshot
    every: 0.005
    file: high
    region: {lo: [0.0, 0.0, 0.006], hi: [0.008, 0.005, 0.04]}
