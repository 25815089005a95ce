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
"$vb" analyze "$work/nothing" >"$work/out.txt" 2>&1; [ $? = 2 ] || fail "analyze of a missing run should exit 2"
echo "cli analyze: all checks passed"
