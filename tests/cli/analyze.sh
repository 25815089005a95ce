#!/usr/bin/env bash
# vibrobed analyze on recorded frames: summary, HDF5 and strip; clear error on a non-run.
set -u
vb="$1"; src="$2"; data="$src/tests/cli/data"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$vb" run "$data/tiny_map.yaml" -o "$work/r" >"$work/out.txt" 2>&1 || { cat "$work/out.txt"; fail "run"; }
ls "$work/r/images/"map_000000.png >/dev/null || fail "no PNG frames"
"$vb" analyze "$work/r" --t-start 0 --t-end 0.05 --lag 0.01 --segments 2 --z-min 0 --z-max 1 >"$work/out.txt" 2>&1 || { cat "$work/out.txt"; fail "analyze"; }
grep -q "^cc.mean: " "$work/r/analysis/summary.txt" || fail "summary has no cc.mean: $(cat "$work/r/analysis/summary.txt")"
[ -s "$work/r/analysis/analysis.h5" ] && [ -s "$work/r/analysis/strip.png" ] || fail "missing analysis outputs"
grep -q "^bubbles.roi.z_min_m: 0$" "$work/r/analysis/summary.txt" || fail "bubble band should default to the CC region"
# The band where bubbles are detected is an option of its own (the paper does not state one).
"$vb" analyze "$work/r" --t-start 0 --t-end 0.05 --lag 0.01 --segments 2 --z-min 0 --z-max 1 --bubble-z-min 0.008 \
  --bubble-z-max 0.024 >"$work/out.txt" 2>&1 || { cat "$work/out.txt"; fail "analyze with a bubble band"; }
grep -q "^bubbles.roi.z_min_m: 0.008$" "$work/r/analysis/summary.txt" || fail "bubble band bottom: $(grep roi "$work/r/analysis/summary.txt")"
grep -q "^bubbles.roi.z_max_m: 0.024$" "$work/r/analysis/summary.txt" || fail "bubble band top"
grep -q "^cc.roi.z_max_m: 1$" "$work/r/analysis/summary.txt" || fail "the CC region must not move with the bubble band"
# A band outside the frames (they span z = 0-0.032 m): a clear error, exit 2.
"$vb" analyze "$work/r" --t-start 0 --t-end 0.05 --lag 0.01 --segments 2 --z-min 0 --z-max 1 --bubble-z-min 0.25 --bubble-z-max 0.5 \
  >"$work/out.txt" 2>&1; [ $? = 2 ] || fail "a bubble band outside the frames should exit 2"
grep -q "bubble band .* holds no cell of the frames .* span z = \[0, 0.032\] m" "$work/out.txt" || fail "band message: $(cat "$work/out.txt")"
"$vb" analyze "$work/nothing" >"$work/out.txt" 2>&1; [ $? = 2 ] || fail "analyze of a missing run should exit 2"
echo "cli analyze: all checks passed"
