# The slice comparison (issue 11) with the distributor as a porous zone (method*_porous.yaml):
# the runs hold the bed's beads only and need no distributor pour. Method 4 at A = 4.5 mm first
# (the paper: CC > 0.8 only there), then Method 3 at 4.5 mm and free bubbling (Method 4, A = 0);
# where time allows Method 1 at 4.5 mm and Method 4 at 3.0 and 6.0 mm. Each run is 4 s; CC over
# t = 2-4 s, lag 0.4 s, two segments (the paper: 2-8 s, three segments).
#   vibrobed sweep pipelines/slice/sweep_porous.yaml --check
#   vibrobed sweep pipelines/slice/sweep_porous.yaml --emit-jobs jobs/   # one resumable job per run
#   vibrobed sweep pipelines/slice/sweep_porous.yaml --gather-only        # table and figures
# About 8 h per run on one core of this machine (DEM 1e-5 s: 2.1e11 particle-steps).
output_dir: results/slice_sweep_porous
amplitude_key: components.shaker.amplitude
analysis: {t_start: 2.0, t_end: 4.0, lag: 0.4, segments: 2, z_min: 0.064, z_max: 0.126, threshold: 0.8}
runs:
  - {name: method4_A4.5mm, method: method4, pipeline: method4_porous.yaml, amplitude: 4.5e-3}
  - {name: method3_A4.5mm, method: method3, pipeline: method3_porous.yaml, amplitude: 4.5e-3}
  - {name: method4_A0.0mm, method: method4, pipeline: method4_porous.yaml, amplitude: 0.0}
  - {name: method1_A4.5mm, method: method1, pipeline: method1_porous.yaml, amplitude: 4.5e-3}
  - {name: method4_A3.0mm, method: method4, pipeline: method4_porous.yaml, amplitude: 3.0e-3}
  - {name: method4_A6.0mm, method: method4, pipeline: method4_porous.yaml, amplitude: 6.0e-3}
