# A sweep for the Python tests (tests/python/test_vibrobed.py): the synthetic frames of
# tests/cli/data/tiny_map.yaml, three runs of a fraction of a second. The runs need an
# "amplitude" to sweep; this one only sets the PNG's grey scale (png_eps_min), so the table's
# format is the real one while the runs stay trivial.
output_dir: results/python_test_sweep
amplitude_key: components.map.png_eps_min
analysis: {t_start: 0.0, t_end: 0.05, lag: 0.01, segments: 2, z_min: 0.0, z_max: 1.0}
methods:
  - {name: alpha, pipeline: ../../cli/data/tiny_map.yaml, amplitudes: [0.3, 0.2]}
  - {name: beta, pipeline: ../../cli/data/tiny_map.yaml, amplitudes: [0.25]}
