# method4 on the slice with the virtual distributor as a porous zone (../methods/porous_distributor.yaml):
# the run holds the bed's 533,336 beads only and needs no distributor pour (sweep_porous.yaml).
# The zone is the column's poured layer (the same pour at 30 mm width: z = 16.99-45.58 mm, Sauter
# diameter 0.49 mm) with the voidage at which its Ergun drop matches that packed layer's measured
# one, 0.415 (the layer's mean is 0.426; on the 2 mm grid the packed layer resists 11-12 % more than
# Ergun at its mean: README "The distributor as a porous zone"). Fluidized and vibrated (the
# column, Method 3, A = 4.5 mm, U = 0.30 m/s, t = 0.1-0.3 s) the zone at 0.415 gives the packed
# layer's distributor drop within 3 % and the bed's drop above z = 52 mm (clear of the moving
# distributor) within 0.1 % in the mean and 11 % in the fluctuation (docs/validation/slice.md).
extend: [scene.yaml, ../methods/method4.yaml, ../methods/porous_distributor.yaml]
run: {output_dir: results/slice_method4_porous}
components:
  distributor: {file: ~, stand_in: ~, voidage: 0.415, diameter: 4.9e-4, z_range: [0.0169876, 0.0455778]}
