# Speed against error for the whole run (issue 12): the column (Method 3, A = 4.5 mm, U = 0.30 m/s,
# a bed that bubbles) for 0.3 s from its packing, once per setting, each against the finest run
# (DEM step 2e-6 s; the paper's 1e-6 s would take twice as long again on two cores).
#   vibrobed sweep pipelines/column/sweep_accuracy.yaml -j 1
#   PYTHONPATH=python python3 -m vibrobed.accuracy results/column_accuracy --reference dem_dt_2e-6 \
#       --t-start 0.1 --plot results/column_accuracy/accuracy.png
# The errors are of statistics over t = 0.1-0.3 s (the bed bubbles from about 0.05 s): the means
# and fluctuations of the bed and distributor pressure drops, the plenum pressure and the bed
# height, and the time-mean void-fraction map (python/vibrobed/accuracy.py says why not pointwise).
output_dir: results/column_accuracy
set: ["run.end_time=0.3", "run.checkpoint.every=0.05", "components.frames.every=0.01"]
analysis: {t_start: 0.1, t_end: 0.3, lag: 0.1, segments: 1, z_min: 0.05, z_max: 0.08, threshold: 0.8}
runs:
  # The DEM step (Rayleigh time 5.4e-5 s): 2e-6 s is the reference.
  - {name: dem_dt_2e-6, method: dem_dt, pipeline: method3.yaml, set: ["components.dem.dt=2.0e-6"]}
  - {name: dem_dt_5e-6, method: dem_dt, pipeline: method3.yaml, set: ["components.dem.dt=5.0e-6"]}
  - {name: dem_dt_1e-5, method: dem_dt, pipeline: method3.yaml}
  - {name: dem_dt_2e-5, method: dem_dt, pipeline: method3.yaml, set: ["components.dem.dt=2.0e-5"]}
  - {name: dem_dt_2.5e-5, method: dem_dt, pipeline: method3.yaml, set: ["components.dem.dt=2.5e-5"]}
  # Coupling at every DEM step instead of once per gas step (the case files' explicit coupling).
  - {name: coupling_every_dem_step, method: coupling, pipeline: method3.yaml, set: ["components.coupling.dt=1.0e-5"]}
  # The gas step, with the coupling once per gas step.
  - {name: gas_dt_5e-5, method: gas_dt, pipeline: method3.yaml, set: ["components.gas.dt=5.0e-5", "components.coupling.dt=5.0e-5"]}
  - {name: gas_dt_2e-4, method: gas_dt, pipeline: method3.yaml, set: ["components.gas.dt=2.0e-4", "components.coupling.dt=2.0e-4"]}
  # Void fraction and interpolation schemes.
  - {name: eps_centroid, method: schemes, pipeline: method3.yaml, set: ["components.coupling.void_fraction_method.method=centroid"]}
  - {name: interp_trilinear, method: schemes, pipeline: method3.yaml, set: ["components.coupling.interpolation.method=trilinear"]}
  # The distributor as a porous zone (Ergun with the packed layer's voidage and bead size) instead
  # of the packed layer of beads (issue 12 item 3); compare it with dem_dt_1e-5, its packed twin.
  - {name: distributor_porous, method: distributor, pipeline: method3_porous.yaml}
  # The settings the table points to for long runs: porous distributor, DEM step 1e-5 s, gas
  # step and coupling 2e-4 s (20 DEM steps per gas step).
  - {name: chosen_porous_gas_2e-4, method: chosen, pipeline: method3_porous.yaml, set: ["components.gas.dt=2.0e-4", "components.coupling.dt=2.0e-4"]}
  # The same with the zone's voidage set so that its Ergun drop matches the packed layer's
  # measured one (0.415 instead of the packing's mean 0.426: README "The distributor as a porous
  # zone").
  - {name: chosen_porous_0.415_gas_2e-4, method: chosen, pipeline: method3_porous.yaml, set: ["components.gas.dt=2.0e-4", "components.coupling.dt=2.0e-4", "components.distributor.voidage=0.415"]}
  # The gas step's convergence tolerances loosened (mass 1e-6 -> 1e-5, momentum 1e-4 -> 3e-4):
  # fewer outer iterations per step.
  - {name: gas_tolerances_loose, method: gas_tolerance, pipeline: method3.yaml, set: ["components.gas.solver.mass_tolerance=1.0e-5", "components.gas.solver.momentum_tolerance=3.0e-4"]}
