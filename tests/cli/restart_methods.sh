#!/usr/bin/env bash
# Exact restart of the coupled CFD-DEM (issue 6's required test): Method 1 (moving frame: gravity
# and inlet oscillate) and Method 4 (moving distributor, plate and side walls) on the mini scene.
# A run of T = 4 ms continued from its checkpoint at T/2 gives probe outputs identical to the
# uninterrupted run, bit for bit (vibrobed diff --rtol 0 --atol 0). The reference is the
# uninterrupted run itself: any state a component forgets to save (gas fields, previous-step
# void fraction, solver guesses, adaptive step, contact histories, the shaker's clock) shows up
# as a difference (removing any one of the gas's saved fields makes this test fail). The coupling
# is also run at the DEM step (force recomputed at every sub-step, reaction averaged), and Method 3
# with the distributor as a porous zone (distributor/porous, which keeps no state of its own).
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { OMP_NUM_THREADS=1 "$@" >"$work/out.txt" 2>&1; local rc=$?; [ $rc -eq 0 ] || { cat "$work/out.txt"; fail "'$*' exited $rc"; }; }
# Probes every gas step, so the diff sees every step on both sides of the restart.
probes=(--set components.monitors.every=0.0001 --set components.laws.every=0.0001 --set components.frames.every=0.0005
        --set components.frames.png=false --set components.fields.every=0.001)

check_method() {
  local label="$1" m="$2"; shift 2
  local file="$src/pipelines/mini/$m.yaml"
  run "$vb" run "$file" -o "$work/$label-full" "${probes[@]}" "$@" --set run.end_time=0.004 --set run.checkpoint.every=-1
  run "$vb" run "$file" -o "$work/$label-split" "${probes[@]}" "$@" --set run.end_time=0.002 --set run.checkpoint.every=-1
  ls "$work/$label-split/checkpoints/"*.h5 >/dev/null 2>&1 || fail "$m: no checkpoint written"
  run "$vb" run --resume "$work/$label-split" --set run.end_time=0.004
  grep -q "restarting from" "$work/out.txt" || fail "$m: no restart line"
  for f in probes.h5 fields.h5; do
    [ -f "$work/$label-full/$f" ] || continue
    "$vb" diff "$work/$label-full/$f" "$work/$label-split/$f" --rtol 0 --atol 0 >"$work/diff.txt" 2>&1 ||
      { cat "$work/diff.txt"; fail "$m: $f differs after the restart"; }
  done
  echo "$m $*: restart at T/2 bitwise identical to the uninterrupted run"
}

check_method m1 method1
check_method m4 method4
check_method m4-substep-coupling method4 --set components.coupling.dt=1.0e-5
check_method m3-porous method3_porous
# SIGKILL in the middle of a coupled run (probes flushed every gas step, a checkpoint every 5 gas
# steps): what was flushed stays readable, and the resumed run equals the uninterrupted one.
file="$src/pipelines/mini/method4.yaml"
OMP_NUM_THREADS=1 "$vb" run "$file" -o "$work/killed" "${probes[@]}" --set run.end_time=0.5 --set run.checkpoint.every_steps=5 \
  --set run.checkpoint.keep=100 >"$work/killed.log" 2>&1 &
pid=$!
n=0
for _ in $(seq 1 600); do
  sleep 0.1
  n=$(ls "$work/killed/checkpoints/" 2>/dev/null | grep -c '\.h5$')
  [ "$n" -ge 2 ] && break
done
kill -9 $pid; wait $pid 2>/dev/null
[ "$n" -ge 2 ] || { cat "$work/killed.log"; fail "no checkpoints of the coupled run before the kill"; }
rows=$(/usr/bin/python3 -c "import h5py; print(len(h5py.File('$work/killed/probes.h5','r')['monitors/time']))") ||
  fail "probes.h5 unreadable after SIGKILL"
latest=$(ls "$work/killed/checkpoints/"checkpoint_*.h5 | tail -1)
tick=$(basename "$latest" .h5 | sed 's/checkpoint_0*//')
t_end=$(/usr/bin/python3 -c "print(repr(($tick + 100) * 1e-5))")   # ten gas steps further
run "$vb" run --resume "$work/killed" --set run.end_time="$t_end"
run "$vb" run "$file" -o "$work/straight" "${probes[@]}" --set run.end_time="$t_end" --set run.checkpoint.every=-1
"$vb" diff "$work/straight/probes.h5" "$work/killed/probes.h5" --rtol 0 --atol 0 >"$work/diff.txt" 2>&1 ||
  { cat "$work/diff.txt"; fail "the resumed coupled run differs from the uninterrupted one"; }
echo "method4 killed with SIGKILL after $n checkpoints ($rows probe rows flushed), resumed to t = $t_end s: bitwise identical"
echo "cli restart_methods: all checks passed"
