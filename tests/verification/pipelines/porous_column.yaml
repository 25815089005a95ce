# A gas column holding only a distributor/porous zone, no particles (no DEM, no coupling): the
# pressure drop across it against Ergun's equation. 4 x 4 x 40 mm on 2 mm cells, free-slip side
# walls (no wall friction: a 1-D flow), the zone 11-31 mm (its edges cut cells in half) of
# voidage 0.45 and d_p = 0.49 mm, the gas entering at U. Used by
# tests/verification/test_porous_distributor.cpp, which runs it with
#   vibrobed run tests/verification/pipelines/porous_column.yaml -o DIR \
#     --set components.inlet.superficial_velocity=U [--set 'components.zone.motion=shaker' ...]
run: {end_time: 0.02, output_dir: results/porous_column, progress_interval: 100.0, threads: 1}
components:
  gravity: {type: gravity/constant, acceleration: [0.0, 0.0, -9.81]}
  inlet: {type: inlet/velocity, superficial_velocity: 0.3}
  # Read only when the test sets components.zone.motion=shaker (the moving-zone case).
  shaker: {type: motion/shaker, amplitude: 0.004, frequency: 2.0}
  zone:
    type: distributor/porous
    dt: 1.0e-4
    z_range: [0.011, 0.031]
    voidage: 0.45
    diameter: 4.9e-4
  gas:
    type: gas/vans
    dt: 1.0e-4
    grid: {lo: [0.0, 0.0, 0.0], hi: [0.004, 0.004, 0.04], cells: [2, 2, 20], cell_size: 0.002}
    x_walls: free_slip
    y_walls: free_slip
    inlet: inlet
    void_fraction: void_fraction
    exchange: interphase_exchange
  # Horizontal means of the cell pressures at 3 mm and 39 mm: 8 mm below the zone and above it.
  pressure_drop: {type: probe/pressure_drop, every: 1.0e-3, spans: {zone: [0.003, 0.039]}}
  points: {type: probe/point_monitor, every: 1.0e-3, points: {inlet: [0.002, 0.002, 0.001], outlet: [0.002, 0.002, 0.039]}}
