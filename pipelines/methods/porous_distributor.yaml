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
# Where it may stand in for the packed layer (README "The distributor as a porous zone"): the
# zone takes Ergun's pressure drop for the layer's mean voidage and Sauter diameter (gas only,
# within 1 %), the packed layer on the 2 mm grid does not: 7-17 % less on the mini scene (two
# cells thick: its edge particles see void fractions mixed with the plenum's), 11-12 % more on
# the column (14 cells: a dense interior, eps = 0.40, inside loose skins; it matches the zone at
# voidage: 0.415 instead of its mean 0.426). Fluidized (mini, Method 3, 0.6 m/s) the plenum
# pressure is 2.8-7.6 % above the packed layer's and the bed's drop 4.5-9.3 % (two packed runs:
# 0.2 %, 0.6 %); the run is 1.12-1.15 x faster, the coupling 1.5-1.6 x. So: use it where the
# distributor need only spread the gas with Ergun's resistance for the layer (set `voidage` to
# match a packed layer's measured drop), not where results must match packed-particle runs to
# a few per cent.
components:
  distributor:
    type: distributor/porous
    material: ~
    dt: 1.0e-4                      # the gas step of every shipped scene
    particle_void_fraction: particle_void_fraction
    particle_exchange: particle_exchange
  dem: {groups: [bed]}
  coupling: {void_fraction: particle_void_fraction, exchange: particle_exchange}
