# Variant (issue 12, item 3): the virtual distributor as a porous zone (distributor/porous) that
# only the gas sees, instead of its particles. Add it after a method fragment that has the DEM-only
# plate (Methods 1, 1o, 3, 4, 4o), e.g.
#   extend: [scene.yaml, ../methods/method3.yaml, ../methods/porous_distributor.yaml]
# The zone takes its extent, voidage and Sauter diameter from the scene's distributor packing
# (`file`, or its `stand_in` under vibrobed check) and follows the method's `motion:` (the
# shaker in Methods 3-4o, fixed in 1 and 1o). The coupling's outputs are renamed: the zone reads
# the particles' void fraction and drag and writes their sum with its own for the gas, under the
# names the gas already reads. The DEM no longer holds the distributor's particles.
# NOT for Method 2: without a plate the bed rests on the distributor's particles, which a porous
# zone does not have.
# Where it may stand in for the packed layer (README "The distributor as a porous zone", measured
# on the mini scene): the zone takes Ergun's pressure drop for the layer's voidage and diameter
# (gas only: 66.9 Pa against Ergun's 66.5 Pa), where the packed layer, two 2 mm cells thick there,
# takes 7 % (square-filter interpolation) to 17 % (trilinear) less, its edge particles seeing
# void fractions mixed with the plenum's. Fluidized (Method 3, U = 0.6 m/s) the plenum pressure
# is 2.8 % (square filter) to 7.6 % (trilinear) above the packed layer's, the bed's pressure drop
# 4.5-9.3 % (two packed runs differ by 0.2 % and 0.6 %); the run is 1.12-1.15 x faster, the
# coupling 1.5-1.6 x. So: where Ergun's resistance of the layer is what matters, not the packed
# layer's own grid-dependent one (or set `voidage` to match a packed layer's measured drop); a
# layer many cells thick (the paper's, 15 cells) has less weight in its edges than the mini's.
components:
  distributor:
    type: distributor/porous
    material: ~
    dt: 1.0e-4                      # the gas step of every shipped scene
    particle_void_fraction: particle_void_fraction
    particle_exchange: particle_exchange
  dem: {groups: [bed]}
  coupling: {void_fraction: particle_void_fraction, exchange: particle_exchange}
