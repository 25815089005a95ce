# Pours the slice's virtual distributor: 266,341 particles of d = 0.49 mm (half the paper's
# 532,682 for half its width) onto a floor at z = 17 mm; they settle to about 17-47 mm.
# Output: results/slice_pour_distributor/distributor.h5 (read by scene.yaml).
extend: ../paper/pour_distributor.yaml
run: {output_dir: results/slice_pour_distributor}
components:
  box: {x: [0.0, 0.1]}
  distributor_particles:
    generate: {lo: [0.0, 0.0, 0.0175], hi: [0.1, 0.01, 0.155], count: 266341}
  dem:
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.1, 0.01, 0.16]}
