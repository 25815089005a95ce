# Pours the reference case's virtual distributor: 532,682 particles of d = 0.49 mm onto a
# temporary floor at z = 17 mm (the top of the plenum); they settle to about 17-47 mm.
# Output: results/paper_pour_distributor/distributor.h5 (read by scene.yaml). The pour uses a DEM
# step of 1e-5 s (0.15 T_R) and a low restitution only to settle sooner.
run: {end_time: 0.3, output_dir: results/paper_pour_distributor, progress_interval: 60.0}
components:
  gravity: {type: gravity/constant}
  box: {type: walls/box, x: [0.0, 0.2], y: [0.0, 0.01], floor: 0.017, top: 0.16, material: glass}
  distributor_particles:
    type: particles/group
    material: glass
    generate: {lo: [0.0, 0.0, 0.0175], hi: [0.2, 0.01, 0.155], diameter: {mean: 0.49e-3}, count: 532682, seed: 1}
  dem:
    type: particles/dem
    dt: 1.0e-5
    groups: [distributor_particles]
    walls: [box]
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.2, 0.01, 0.16]}
    materials:
      glass: {density: 2500.0, youngs_modulus: 1.0e6, poisson_ratio: 0.22, restitution_normal: 0.3, restitution_tangential: 0.3, friction: 0.35}
  state:
    type: probe/scalar_series
    every: 0.01
    quantities:
      kinetic_energy: {data: particles.kinetic_energy, units: J}
      bed_height: {data: particles.bed_height, units: m}
  save: {type: probe/packing_writer, every: 0.3, file: distributor.h5}
