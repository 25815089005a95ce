#!/usr/bin/env bash
# A coupled run stopped by SIGTERM resumes as if it had never stopped. In mini Method 4 the DEM
# steps ten times (1e-5 s) per gas and coupling step (1e-4 s): the coupling writes an interval's
# void fraction and gas reaction at its start and the gas reads them at its end, so a run stops
# only at the end of a macro step, where every component's interval ends and no such value is in
# flight. (A stop at any tick once left a slice run's checkpoint at tick 34656, mid-interval: the
# resumed gas step met no reaction and failed.) Checked: the stop's checkpoint falls on a macro
# step, and the resumed run's probes and fields match the uninterrupted run's to the bit.
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMP_NUM_THREADS=1
pipe="$src/pipelines/mini/method4.yaml"
common=(--set run.end_time=0.02 --set run.checkpoint.every=0.001 --set run.progress_interval=100)

"$vb" run "$pipe" -o "$work/straight" "${common[@]}" >"$work/straight.txt" 2>&1 ||
  { cat "$work/straight.txt"; fail "the uninterrupted run exited $?"; }
"$vb" run "$pipe" -o "$work/stopped" "${common[@]}" >"$work/stopped.txt" 2>&1 &
pid=$!
for _ in $(seq 1 300); do
  sleep 0.05
  ls "$work/stopped/checkpoints/" 2>/dev/null | grep -q '^checkpoint_.*\.h5$' && break
done
sleep 0.3
kill -TERM $pid; wait $pid; code=$?
line=$(grep "stopped by signal 15" "$work/stopped.txt") || { cat "$work/stopped.txt"; fail "the run did not stop on SIGTERM (exit $code; finished first?)"; }
latest=$(ls "$work/stopped/checkpoints/"checkpoint_*.h5 | tail -1)
tick=$(basename "$latest" .h5 | sed 's/checkpoint_0*//')
[ $((tick % 10)) = 0 ] || fail "the stop's checkpoint is at tick $tick, inside a macro step of 10 ticks ($line)"
"$vb" run --resume "$work/stopped" >"$work/resumed.txt" 2>&1 || { cat "$work/resumed.txt"; fail "the resume exited $?"; }
for f in probes.h5 fields.h5; do
  "$vb" diff "$work/straight/$f" "$work/stopped/$f" --rtol 0 --atol 0 >"$work/diff.txt" 2>&1 ||
    { cat "$work/diff.txt"; fail "stopped at tick $tick and resumed: $f differs from the uninterrupted run"; }
done
echo "cli stop_mid_interval: SIGTERM stops a coupled run at a macro step's end (tick $tick); resumed, it matches the uninterrupted run bitwise"
