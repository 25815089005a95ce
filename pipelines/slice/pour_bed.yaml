# Pours the slice's bed: 533,336 particles (half the paper's 1,066,671 for half its width;
# normal, mean 0.5 mm, sd 0.03 mm, truncated to 0.4-0.6 mm) onto the plate at z = 47 mm; the
# settled fill is about 60 mm.
# Pour protocol: friction 0.1 during the pour (the runs use the paper's 0.35). The paper pour's
# settings (mu = 0.35, e = 0.3) leave beds at this depth (10 mm = 20 diameters) loose: a 20 x 10 mm
# column with a 30 mm fill settled at eps = 0.42 and fluidized at about 0.25 m/s, above the
# paper's 0.22 m/s. Without friction they pack too densely: the column (../column, 30 x 10 mm,
# 66,667 beads) settled at eps = 0.35 in its core and fluidized at 0.17 m/s (plateau 0.91 of the
# weight). With mu = 0.1 the column settled at eps = 0.37 in its core (0.39 over the fill) and
# gave Umf = 0.20 m/s, plateau 0.96-0.97 (python -m vibrobed.umf on pipelines/column/umf.yaml;
# docs/validation/slice.md).
# On the slice itself (its 56 mm fill is twice the column's) this protocol packed denser: eps =
# 0.356 at the bottom of the fill (the column: 0.374), Umf = 0.171 m/s, plateau 0.945
# (docs/validation/slice.md). A looser pour (friction about 0.2) is the next step:
#   vibrobed run pipelines/slice/pour_bed.yaml --set components.dem.materials.glass.friction=0.2
# Output: results/slice_pour_bed/bed.h5; the committed copy is packings/bed.h5 (float32), which
# scene.yaml reads.
extend: ../paper/pour_bed.yaml
run: {output_dir: results/slice_pour_bed}
components:
  box: {x: [0.0, 0.1]}
  bed_particles:
    generate: {lo: [0.0, 0.0, 0.0475], hi: [0.1, 0.01, 0.159], count: 533336}
  dem:
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.1, 0.01, 0.3]}
    materials:
      glass: {friction: 0.1}
