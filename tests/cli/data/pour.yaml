# A monodisperse pour (1600 glass beads, d = 0.5 mm) into an 8 x 5 mm box, used by pour_settles.sh.
run: {end_time: 0.08, progress_interval: 100}
components:
  gravity: {type: gravity/constant}
  box: {type: walls/box, x: [0, 0.008], y: [0, 0.005], floor: 0.0, top: 0.04, material: glass}
  bed:
    type: particles/group
    material: glass
    generate: {lo: [0, 0, 0.0005], hi: [0.008, 0.005, 0.035], diameter: {mean: 5.0e-4}, count: 1600, seed: 5}
  dem:
    type: particles/dem
    dt: 1.0e-5
    groups: [bed]
    walls: [box]
    domain: {lo: [0, 0, -0.005], hi: [0.008, 0.005, 0.04]}
    materials:
      glass: {youngs_modulus: 1.0e6, poisson_ratio: 0.22, restitution_normal: 0.3, restitution_tangential: 0.3, friction: 0.35}
  state:
    type: probe/scalar_series
    every: 0.01
    quantities:
      kinetic_energy: {data: particles.kinetic_energy, units: J}
      bed_height: {data: particles.bed_height, units: m}
  save: {type: probe/packing_writer, every: 0.08, file: bed.csv}
