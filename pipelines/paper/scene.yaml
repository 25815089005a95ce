# The reference case of Guo et al. (2024), complete (docs/CASE.md): bed
# 200 x 10 x 160 mm on a 2 mm grid (100 x 5 x 80 cells), plenum 0-17 mm, virtual distributor
# 17-47 mm (532,682 particles, d = 0.49 mm), plate at 47 mm, 1,066,671 bed particles (normal,
# mean 0.5 mm, sd 0.03 mm, truncated to 0.4-0.6 mm, 60 mm fill), E = 1e6 Pa, nu = 0.22,
# e_n = e_t = 0.9, mu = 0.35, rho_p = 2500 kg/m^3, air at 293.15 K, U = 0.30 m/s, f = 5 Hz,
# A = 4.5 mm, DEM step 1e-6 s, gas step 1e-4 s, 8 s, outputs every 0.02 s, point monitors at
# (100 mm, 2 mm) and (100 mm, 158 mm) mid-depth every 0.005 s.
# The packings come from pour_distributor.yaml and pour_bed.yaml (run those first, on a cluster;
# see README "The full case"). Method files: method1.yaml ... method4o.yaml.
run:
  end_time: 8.0
  output_dir: results/paper
  progress_interval: 60.0
  checkpoint: {every: 0.02, keep: 5}
components:
  shaker: {type: motion/shaker, amplitude: 0.0045, frequency: 5.0}
  gravity: {type: gravity/constant, acceleration: [0.0, 0.0, -9.81]}
  inlet: {type: inlet/velocity, superficial_velocity: 0.30, shaker: shaker}
  box: {type: walls/box, x: [0.0, 0.2], y: [0.0, 0.01], top: 0.16, material: glass}
  plate: {type: walls/plate, z: 0.047, material: glass}
  # The packings come from pour_distributor.yaml and pour_bed.yaml (run those first). Until they
  # exist, `vibrobed check` builds the case with the stand-ins: a few thousand particles where the
  # pours put theirs (vibrobed run never uses them).
  distributor:
    type: distributor/packed
    material: glass
    file: ../../results/paper_pour_distributor/distributor.h5
    stand_in: {lo: [0.0, 0.0, 0.0172], hi: [0.2, 0.01, 0.0465], diameter: {mean: 4.9e-4}, count: 2000}
  bed:
    type: particles/group
    material: glass
    file: ../../results/paper_pour_bed/bed.h5
    stand_in: {lo: [0.0, 0.0, 0.048], hi: [0.2, 0.01, 0.108], diameter: {mean: 5.0e-4, sd: 3.0e-5, min: 4.0e-4, max: 6.0e-4},
               count: 2000}
  dem:
    type: particles/dem
    dt: 1.0e-6
    tangential_damping: two_sevenths_mass   # MFiX's eta_t with (2/7) m*, as the case files compute it
    groups: [bed, distributor]
    walls: [box, plate]
    separating_wall: plate
    fluid_forces: fluid_forces
    domain: {lo: [0.0, 0.0, 0.0], hi: [0.2, 0.01, 0.16]}
    materials:
      glass: {density: 2500.0, youngs_modulus: 1.0e6, poisson_ratio: 0.22, restitution_normal: 0.9,
              restitution_tangential: 0.9, friction: 0.35, rolling_friction: 0.0}
  coupling:
    # Explicit coupling [case files]: the fluid force is computed once per gas step and held over
    # its 100 DEM sub-steps.
    type: coupling/cfd_dem
    dt: 1.0e-4
    drag_law: gidaspow
    void_fraction_method: {method: divided_particle_volume, filter_width: 0.0005, minimum: 0.37}
    # Gas to particles as the case files do it (SQUARE_DPVM, 0.5 mm): the cell value except
    # within 0.25 mm of a face, so bubble edges are not smeared across the Gidaspow switch.
    interpolation: {method: square_filter, filter_width: 0.0005}
  gas:
    type: gas/vans
    dt: 1.0e-4
    grid: {lo: [0.0, 0.0, 0.0], hi: [0.2, 0.01, 0.16], cells: [100, 5, 80], cell_size: 0.002}
    inlet: inlet
    void_fraction: void_fraction
    exchange: interphase_exchange
    # Over MPI ranks each rank assembles and solves a box of cells of a grid along x and z, the
    # one with the least halo (README "One run over many ranks": slabs along z on 2 and 3 ranks,
    # 4 x 6 boxes on 24); on one rank the same solvers, PFMG being the faster pressure solve there too.
    solver: {convection: smart, pressure_solver: pfmg, decomposition: boxes}
  points:
    type: probe/point_monitor
    every: 0.005
    points:
      bottom: [0.1, 0.005, 0.002]
      top: [0.1, 0.005, 0.158]
  pressure_drop: {type: probe/pressure_drop, every: 0.005, spans: {distributor: [0.017, 0.047], bed: [0.047, 0.158]}}
  monitors:
    type: probe/scalar_series
    every: 0.005
    quantities:
      bed_kinetic_energy: {data: particles.kinetic_energy, units: J}
      bed_height: {data: particles.bed_height, units: m}
      particles_outside: {data: particles.outside, units: "1"}
      gas_mass: {data: gas.mass, units: kg}
  laws: {type: probe/law_series, every: 0.005, vector_laws: [gravity, inlet], motion_laws: [shaker]}
  frames: {type: probe/void_fraction_map, every: 0.02, field: gas.void_fraction}
  fields: {type: probe/field_snapshot, every: 0.02, fields: [gas.void_fraction, gas.pressure, gas.velocity]}
