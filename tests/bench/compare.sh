#!/usr/bin/env bash
# Every benchmark of two builds alternately in one command (these machines are noisy: compare
# ratios within one run):  bash tests/bench/compare.sh OLD_BUILD/tests NEW_BUILD/tests
# The DEM scenes at their defaults (the issue's scenes: the shaken bed's 0.2 s include the
# landings; its first 0.05 s, the bed in flight, ran 1.6 times faster), about 15 minutes on 2
# quiet cores; the gas step 10 steps, trilinear and square-filter interpolation.
# QUICK=1: the shortened forms of 2026-12-17 (peer 3000 steps, shaken 0.05 s, bubbling a 12 mm
# fill fluidized 0.03 s and timed 0.01 s), about 4 minutes; not the issue's figures.
set -u
old="$1"; new="$2"; src="$(cd "$(dirname "$0")/../.." && pwd)"
peer="$src/pipelines/dem/packings/peer_scene.h5"
if [ "${QUICK:-0}" = 1 ]; then
  peer_steps=3000 shaken=(env SHAKEN_TIME=0.05) bubbling=(env BUBBLING_FILL=0.012 BUBBLING_FLUIDIZE=0.03 BUBBLING_TIME=0.01)
else
  peer_steps=5000 shaken=(env) bubbling=(env)
fi
for b in "$old" "$new"; do echo "# $b"; "$b/bench_dem_peer" "$peer" "$peer_steps" 1,2; done
for b in "$old" "$new"; do echo "# $b"; "${shaken[@]}" "$b/bench_dem_moving" shaken 1,2; done
for b in "$old" "$new"; do echo "# $b"; "${bubbling[@]}" "$b/bench_dem_moving" bubbling 1,2; done
for b in "$old" "$new"; do echo "# $b"; for t in 1 2; do OMP_WAIT_POLICY=passive "$b/bench_gas_step" 200000 10 smart $t; done; done
for b in "$old" "$new"; do echo "# $b"; COUPLING_INTERPOLATION=square_filter "$b/bench_gas_step" 200000 10 smart 1; done
