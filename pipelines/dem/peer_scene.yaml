# The DEM throughput scene (docs/CASE.md, "The DEM throughput scene") as a pipeline: 21,193 glass
# beads, d = 0.5 mm, settled in a 20 x 10 mm box whose floor vibrates as z = 4.5 mm sin(2 pi 5 t).
# The packing is packings/peer_scene.h5; pour_peer_scene.yaml pours an equivalent one.
# The timing table at the end reports particle-steps per second for comparison with
# tests/bench/bench_dem_peer (the same scene without the framework around it).
description: DEM throughput scene, floor vibrating at 5 Hz, 4.5 mm
run:
  end_time: 0.005          # 5000 DEM steps
  output_dir: results/peer_scene
  progress_interval: 2.0
components:
  shaker: {type: motion/shaker, amplitude: 0.0045, frequency: 5.0}
  gravity: {type: gravity/constant, acceleration: [0.0, 0.0, -9.81]}
  box:
    type: walls/box
    x: [0.0, 0.02]
    y: [0.0, 0.01]
    floor: 0.0
    top: 0.04
    material: glass
    floor_motion: shaker
  bed:
    type: particles/group
    material: glass
    file: packings/peer_scene.h5
  dem:
    type: particles/dem
    dt: 1.0e-6
    groups: [bed]
    walls: [box]
    domain: {lo: [0.0, 0.0, -0.005], hi: [0.02, 0.01, 0.04]}
    materials:
      glass:
        density: 2500.0
        youngs_modulus: 1.0e6
        poisson_ratio: 0.22
        restitution_normal: 0.9
        restitution_tangential: 0.9
        friction: 0.35
  bed_state:
    type: probe/scalar_series
    every: 5.0e-4
    quantities:
      kinetic_energy: {data: particles.kinetic_energy, units: J}
      bed_height: {data: particles.bed_height, units: m}
      outside: {data: particles.outside, units: "1"}
