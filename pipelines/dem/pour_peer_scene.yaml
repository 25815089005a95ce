# Pours the DEM throughput scene's bed again (docs/CASE.md, "The DEM throughput scene"): 21,193
# glass beads of d = 0.5 mm dropped from a loose lattice (29 layers, 15 mm) into the 20 x 10 mm box
# and settled under gravity on the still floor z = 0, into a bed about 12 mm deep.
#
#   vibrobed run pipelines/dem/pour_peer_scene.yaml -o results/pour_peer_scene --overwrite
#   cp results/pour_peer_scene/peer_scene.h5 pipelines/dem/packings/
#
# Run time: 10,000 steps of 1e-5 s (0.1 s: the beads land by 0.06 s, then the kinetic energy
# falls to 2e-5 of its peak), 225 s wall with OMP_NUM_THREADS=2 on the 2-core development machine
# under load (117 s of CPU; 9.6e5 particle-steps/s). What it gave there: 21,193 beads, none
# lost, top of the bed 12.9 mm, solid fraction 0.595 up to the 99th percentile of the centre
# heights (the repository's packing: 12.3 mm and 0.598 by the same measure).
#
# packings/peer_scene.h5 in the repository is the scene's original packing (the bed the other DEM
# codes were timed on, converted without loss from its CSV), not this pour's: a new pour is an
# equivalent bed - same beads, box and depth, packing fraction about 0.595 - but not the same
# positions, so benchmark figures from the two are comparable but not identical. The file is
# written shuffled and deflated, as the repository keeps it.
description: pour of the DEM throughput scene's bed (21,193 beads of 0.5 mm, 20 x 10 mm box)
run: {end_time: 0.1, output_dir: results/pour_peer_scene, progress_interval: 10.0}
components:
  gravity: {type: gravity/constant, acceleration: [0.0, 0.0, -9.81]}
  box: {type: walls/box, x: [0.0, 0.02], y: [0.0, 0.01], floor: 0.0, top: 0.04, material: glass}
  bed:
    type: particles/group
    material: glass
    generate:
      lo: [0.0, 0.0, 0.0]
      hi: [0.02, 0.01, 0.035]
      diameter: {mean: 5.0e-4}
      count: 21193
      seed: 21193
  dem:
    type: particles/dem
    dt: 1.0e-5
    groups: [bed]
    walls: [box]
    domain: {lo: [0.0, 0.0, -0.005], hi: [0.02, 0.01, 0.04]}
    materials:
      # The scene's glass, but for the pour only a restitution of 0.3, so the bed settles in a
      # fraction of the time, and a friction of 0.15, which lands the packing fraction on the
      # scene's 0.595 (a pour from this lattice at the scene's 0.35 stays looser: 0.577, 13.3 mm
      # deep; 0.1 gives 0.605, 0.2 gives 0.587). The benchmark itself runs with 0.9 and 0.35.
      glass: {density: 2500.0, youngs_modulus: 1.0e6, poisson_ratio: 0.22, restitution_normal: 0.3, restitution_tangential: 0.3, friction: 0.15}
  state:
    type: probe/scalar_series
    every: 0.005
    quantities:
      kinetic_energy: {data: particles.kinetic_energy, units: J}
      bed_height: {data: particles.bed_height, units: m}
      outside: {data: particles.outside, units: "1"}
  save: {type: probe/packing_writer, every: 0.1, file: peer_scene.h5}
