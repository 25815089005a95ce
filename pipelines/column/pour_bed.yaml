# Pours the column's bed: 66,667 particles of the paper's size distribution (normal, mean 0.5 mm,
# sd 0.03 mm, truncated to 0.4-0.6 mm) into a 30 x 10 mm column onto the plate at z = 47 mm; the
# settled fill is 24 mm (top at 70.9 mm; voidage 0.37 in its core, 0.39 over the whole fill with
# the loose layers at the walls and the surface; pour: 0.4 s, 20 min on one loaded core). The
# slice's pour (../slice/pour_bed.yaml) with friction 0.1 during the pour (the runs use the
# paper's 0.35; the slice now pours with 0.2), which gives this bed Umf = 0.194 m/s (umf.yaml).
# Output: results/column_pour_bed/bed.h5; the committed packings/bed.h5 is a copy of it.
extend: ../slice/pour_bed.yaml
run: {output_dir: results/column_pour_bed}
components:
  box: {x: [0.0, 0.03]}
  bed_particles:
    generate: {lo: [0.0, 0.0, 0.0475], hi: [0.03, 0.01, 0.159], count: 66667}
  dem:
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.03, 0.01, 0.3]}
    materials:
      glass: {friction: 0.1}
