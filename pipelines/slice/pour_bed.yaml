# Pours the slice's bed: 533,336 particles (half the paper's 1,066,671 for half its width;
# normal, mean 0.5 mm, sd 0.03 mm, truncated to 0.4-0.6 mm) onto the plate at z = 47 mm; the
# settled fill is about 60 mm.
# Pour protocol: friction 0.3 during the pour (the runs use the paper's 0.35). The paper pour's
# settings (mu = 0.35, e = 0.3) leave beds at this depth (10 mm = 20 diameters) loose: a 20 x 10 mm
# column with a 30 mm fill settled at eps = 0.42 and fluidized at about 0.25 m/s, above the
# paper's 0.22 m/s. Without friction they pack too densely (the column: eps = 0.35 in its core,
# Umf = 0.17 m/s). On the slice (docs/validation/slice.md, python -m vibrobed.umf on umf.yaml):
#   friction 0.1: eps = 0.356 at the bottom of the fill, Umf = 0.171 m/s, plateau 0.945;
#   friction 0.2: eps = 0.380 (0.367 in the core), Umf = 0.196 m/s (-11 %), plateau 0.998;
#   friction 0.3: eps = 0.392 (0.380 in the core), Umf = 0.228 m/s (+3.5 %), plateau 1.018.
# The friction-0.3 pour (this file's) took about 1.5 h on two threads, beside other work, and
# ended with a kinetic energy of 5.0e-12 J, the top of the fill at 105.9 mm (a 58.9 mm fill; the
# paper's is 60 mm).
# Output: results/slice_pour_bed/bed.h5; the committed copy is packings/bed.h5, which scene.yaml
# reads (python3 -m vibrobed.packing compact results/slice_pour_bed/bed.h5 packings/bed.h5:
# float32, gzip).
extend: ../paper/pour_bed.yaml
run: {output_dir: results/slice_pour_bed}
components:
  box: {x: [0.0, 0.1]}
  bed_particles:
    generate: {lo: [0.0, 0.0, 0.0475], hi: [0.1, 0.01, 0.159], count: 533336}
  dem:
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.1, 0.01, 0.3]}
    materials:
      glass: {friction: 0.3}
