# One glass bead (d = 0.5 mm, 2500 kg/m^3) at rest at the centre of a cell of a 2 x 2 x 4-cell
# gas column (2 mm cells, free-slip side walls), gas entering at U = 1 m/s, no gravity: the bead
# is accelerated by the Wen-Yu drag alone. Used by tests/verification/test_coupling_pipelines.cpp
# (CouplingPipeline.OneBeadDragImpulse), which runs it with
#   vibrobed run tests/verification/pipelines/one_bead.yaml -o DIR \
#     --set components.coupling.dt=1.0e-4 (or 1.0e-6) --set run.end_time=1.0e-4 (or 1.0e-3)
# and compares the bead's speed |v| = sqrt(2 KE / m) with an RK4 integration of the drag law.
# The bead sits at the centre of cell (0, 0, 1), so the 0.5 mm filter deposits all of its volume
# in that cell and the coupling interpolates that cell's void fraction at the bead exactly.
run: {end_time: 1.0e-3, output_dir: results/one_bead, progress_interval: 100.0, threads: 1}
components:
  gravity: {type: gravity/constant, acceleration: [0.0, 0.0, 0.0]}
  inlet: {type: inlet/velocity, superficial_velocity: 1.0}
  bead: {type: particles/group, material: glass, file: one_bead.csv}
  dem:
    type: particles/dem
    dt: 1.0e-6
    groups: [bead]
    walls: []
    fluid_forces: fluid_forces
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.004, 0.004, 0.008]}
    materials:
      glass: {density: 2500.0, youngs_modulus: 1.0e6, poisson_ratio: 0.22}
  # dt = the gas step: explicit coupling, the force held over the DEM sub-steps; dt = the DEM
  # step: the force recomputed at every sub-step.
  coupling: {type: coupling/cfd_dem, dt: 1.0e-4, drag_law: wen_yu}
  gas:
    type: gas/vans
    dt: 1.0e-4
    grid: {lo: [0.0, 0.0, 0.0], hi: [0.004, 0.004, 0.008], cells: [2, 2, 4], cell_size: 0.002}
    x_walls: free_slip
    y_walls: free_slip
    inlet: inlet
    void_fraction: void_fraction
    exchange: interphase_exchange
  # Every gas step, so the DEM publishes the particles no more often than the explicit coupling
  # reads them.
  bead_state:
    type: probe/scalar_series
    every: 1.0e-4
    quantities:
      kinetic_energy: {data: particles.kinetic_energy, units: J}
  at_bead: {type: probe/point_monitor, every: 1.0e-4, points: {bead: [0.001, 0.001, 0.003]}}
