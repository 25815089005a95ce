#!/usr/bin/env bash
# The slice's Umf pipeline (pipelines/slice/umf.yaml) runs a few gas steps through `vibrobed run`.
# Its bed's pour takes hours, so the packing is replaced here by a small generated bed where the
# pour would put it (the stand-in's region); everything else is the shipped pipeline (its
# distributor is a porous zone with given voidage, so it needs no packing).
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
OMP_NUM_THREADS=1 "$vb" run "$src/pipelines/slice/umf.yaml" -o "$work/umf" \
  --set run.end_time=3.0e-4 --set run.checkpoint.every=-1 \
  --set components.bed.file=~ \
  --set 'components.bed.generate={lo: [0.0, 0.0, 0.048], hi: [0.1, 0.01, 0.108], diameter: {mean: 5.0e-4, sd: 3.0e-5, min: 4.0e-4, max: 6.0e-4}, count: 3000, seed: 2}' \
  > "$work/log" 2>&1 || { echo "FAIL: the slice Umf pipeline did not run:"; tail -20 "$work/log"; exit 1; }
grep -q "\[done\] *t = 0.0003 s" "$work/log" || { echo "FAIL: no [done] line at t = 0.0003 s"; tail -5 "$work/log"; exit 1; }
[ -s "$work/umf/probes.h5" ] || { echo "FAIL: no probes.h5"; exit 1; }
echo "cli slice_umf_runs: pipelines/slice/umf.yaml ran 3 gas steps ($(grep -o 'stepping loop [0-9.]* s' "$work/log"))"
