# The slice comparison (issue 11): Method 3 and Method 4 at A = 4.5 mm, free bubbling (Method 4
# at A = 0), and, where time allows, Method 1 at 4.5 mm and Method 4 at 3.0 and 6.0 mm. Each run
# is 4 s; CC over t = 2-4 s, lag 0.4 s, two segments (the paper: 2-8 s, three segments).
#   vibrobed sweep pipelines/slice/sweep.yaml --check     # after the pours
#   vibrobed sweep pipelines/slice/sweep.yaml -j 1        # hours per run on a 2-core machine
output_dir: results/slice_sweep
amplitude_key: components.shaker.amplitude
analysis: {t_start: 2.0, t_end: 4.0, lag: 0.4, segments: 2, z_min: 0.064, z_max: 0.126, threshold: 0.8}
methods:
  - {name: method3, pipeline: method3.yaml, amplitudes: [4.5e-3]}
  - {name: method4, pipeline: method4.yaml, amplitudes: [3.0e-3, 4.5e-3, 6.0e-3]}
  - {name: method1, pipeline: method1.yaml, amplitudes: [4.5e-3]}
runs:
  - {name: method4_A0.0mm, method: method4, pipeline: method4.yaml, amplitude: 0.0}
