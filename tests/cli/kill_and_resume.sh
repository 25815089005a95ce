#!/usr/bin/env bash
# A run killed with SIGKILL (possibly in the middle of a write) keeps every probe row it had
# flushed and its latest complete checkpoint, and can be resumed from it; the resumed run then
# matches an uninterrupted run bitwise.
set -u
vb="$1"; src="$2"; demo="$src/pipelines/demo/bouncing_ball.yaml"
py=/usr/bin/python3
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# A long run (400 s of simulated time, ~25 s of wall time) with a checkpoint every simulated second.
"$vb" run "$demo" -o "$work/killed" --set run.end_time=400 --set run.checkpoint.every=1.0 >"$work/log.txt" 2>&1 &
pid=$!
for _ in $(seq 1 100); do
  sleep 0.1
  n=$(ls "$work/killed/checkpoints/" 2>/dev/null | grep -c '\.h5$')
  [ "$n" -ge 2 ] && break
done
kill -9 $pid; wait $pid 2>/dev/null
[ "$n" -ge 2 ] || fail "no checkpoints appeared before the kill"

# What was flushed is readable.
rows=$($py -c "import h5py; print(len(h5py.File('$work/killed/probes.h5','r')['monitor/time']))") || fail "probes.h5 unreadable after SIGKILL"
[ "$rows" -gt 0 ] || fail "no probe rows survived"

# Resume from the latest checkpoint and stop 2 s of simulated time later.
latest=$(ls "$work/killed/checkpoints/"checkpoint_*.h5 | tail -1)
tick=$(basename "$latest" .h5 | sed 's/checkpoint_0*//')
t_end=$($py -c "print(repr(($tick + 200000) * 1e-5))")
"$vb" run --resume "$work/killed" --set run.end_time="$t_end" --set run.checkpoint.every=1.0 >"$work/log2.txt" 2>&1 || { cat "$work/log2.txt"; fail "resume failed"; }

# The same interval without interruption gives the same probe outputs, bit for bit.
"$vb" run "$demo" -o "$work/straight" --set run.end_time="$t_end" --set run.checkpoint.every=1.0 >/dev/null 2>&1 || fail "reference run failed"
"$vb" diff "$work/straight/probes.h5" "$work/killed/probes.h5" --rtol 0 --atol 0 >"$work/diff.txt" 2>&1 || { cat "$work/diff.txt"; fail "resumed run differs from the uninterrupted one"; }
echo "cli kill_and_resume: killed after $n checkpoints with $rows rows flushed; resumed to t = $t_end s bitwise"
