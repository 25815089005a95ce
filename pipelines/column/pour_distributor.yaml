# Pours the column's virtual distributor: 79,902 particles of d = 0.49 mm (the paper's 532,682
# for 200 mm, scaled to 30 mm) onto a floor at z = 17 mm; they settle to about 17-47 mm.
# Output: results/column_pour_distributor/distributor.h5; packings/distributor.h5 is a copy.
extend: ../slice/pour_distributor.yaml
run: {output_dir: results/column_pour_distributor}
components:
  box: {x: [0.0, 0.03]}
  distributor_particles:
    generate: {lo: [0.0, 0.0, 0.0175], hi: [0.03, 0.01, 0.155], count: 79902}
  dem:
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.03, 0.01, 0.16]}
