#!/usr/bin/env bash
# Every benchmark of two builds alternately in one command (these machines are noisy: compare
# ratios within one run):  bash tests/bench/compare.sh OLD_BUILD/tests NEW_BUILD/tests
# Shortened runs (about 4 minutes in all on 2 quiet cores): the peer scene 3000 steps, the shaken
# bed 0.05 s, the bubbling bed a 12 mm fill fluidized 0.03 s and timed 0.01 s; the gas step
# 10 steps, trilinear and square-filter interpolation.
set -u
old="$1"; new="$2"; src="$(cd "$(dirname "$0")/../.." && pwd)"
peer="$src/pipelines/dem/packings/peer_scene.h5"
for b in "$old" "$new"; do echo "# $b"; "$b/bench_dem_peer" "$peer" 3000 1,2; done
for b in "$old" "$new"; do echo "# $b"; SHAKEN_TIME=0.05 "$b/bench_dem_moving" shaken 1,2; done
for b in "$old" "$new"; do echo "# $b"; BUBBLING_FILL=0.012 BUBBLING_FLUIDIZE=0.03 BUBBLING_TIME=0.01 "$b/bench_dem_moving" bubbling 1,2; done
for b in "$old" "$new"; do echo "# $b"; for t in 1 2; do OMP_WAIT_POLICY=passive "$b/bench_gas_step" 200000 10 smart $t; done; done
for b in "$old" "$new"; do echo "# $b"; COUPLING_INTERPOLATION=square_filter "$b/bench_gas_step" 200000 10 smart 1; done
