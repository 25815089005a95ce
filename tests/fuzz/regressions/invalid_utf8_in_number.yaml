# A synthetic field through probe/void_fraction_map and `vibrobed analyze` (command-line test).
run: {end_time: 0.05}
components:
  pattern: {type: test/grid_pattern, dt: 0.0Ü5, writes: eps, cells: [20, 3, 16]}
  map: {type: probe/void_fraction_map, every: 0.005, field: eps}
