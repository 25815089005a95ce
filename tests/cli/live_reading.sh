#!/usr/bin/env bash
# Reading a run while it writes (issue 14, item 1): while `vibrobed run` of
# tests/cli/data/live.yaml writes, plain h5py.File(path, 'r') opens probes.h5 and fields.h5 (and
# the .xmf ParaView reads) and sees every row flushed so far, each equal to its analytic value;
# `vibrobed analyze` and `vibrobed diff` read the live probes.h5; a reader holds both files open
# from the run's first rows to after its end, and the run still ends with exit 0 and outputs
# identical to those of the same run undisturbed.
set -u
vb="$1"; src="$2"; pipe="$src/tests/cli/data/live.yaml"; readers="$src/tests/cli/live_reading.py"
py=""
for c in python3 /usr/bin/python3; do
  if command -v "$c" >/dev/null && "$c" -c "import h5py, numpy" 2>/dev/null; then py="$c"; break; fi
done
[ -n "$py" ] || { echo "SKIP: no Python with h5py and numpy"; exit 77; }
work=$(mktemp -d)
writer=""; holder=""; watcher=""
cleanup() { for p in $writer $holder $watcher; do kill "$p" 2>/dev/null; done; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

# The reference: the same pipeline without its wall-clock pauses (they write nothing).
"$vb" run "$pipe" -o "$work/ref" --set components.pause=null >"$work/ref.txt" 2>&1 || { cat "$work/ref.txt"; fail "reference run"; }

# The live run: about 4 s of wall time (100 pauses of 40 ms).
"$vb" run "$pipe" -o "$work/live" >"$work/live.txt" 2>&1 &
writer=$!
"$py" "$readers" hold "$work/live" "$work/done" >"$work/hold.txt" 2>&1 &
holder=$!
"$py" "$readers" watch "$work/live" "$writer" >"$work/watch.txt" 2>&1 &
watcher=$!

# vibrobed analyze on the live run, as soon as it has frames: it sees part of them.
for _ in $(seq 1 600); do
  "$vb" analyze "$work/live" --t-start 0 --t-end 0.05 --lag 0.01 --segments 1 --z-min 0 --z-max 1 >"$work/analyze.txt" 2>&1 && break
  sleep 0.05
done
frames=$(sed -n 's/^frames: //p' "$work/live/analysis/summary.txt" 2>/dev/null)
[ -n "$frames" ] || { cat "$work/analyze.txt"; fail "vibrobed analyze could not read the live run"; }
# vibrobed diff against the finished reference: the files differ (the live one is shorter),
# which diff reports with exit 1; exit 2 would mean it could not read them.
"$vb" diff "$work/ref/probes.h5" "$work/live/probes.h5" --rtol 0 --atol 0 >"$work/diff_live.txt" 2>&1
diff_rc=$?
# Without HDF5's locks a run guards its directory itself: a second run into it is refused.
"$vb" run "$pipe" -o "$work/live" --overwrite >"$work/second.txt" 2>&1
second_rc=$?
kill -0 "$writer" 2>/dev/null || fail "the run ended before analyze and diff had read it (machine too slow for this test's 4 s run?)"
[ $second_rc = 2 ] && grep -q "is being written by another vibrobed run" "$work/second.txt" ||
  { cat "$work/second.txt"; fail "a second run into the live directory: exit $second_rc (2 and a refusal expected)"; }
[ "$frames" -lt 201 ] || fail "analyze saw all $frames frames: it did not read during the run"
[ $diff_rc = 1 ] || { cat "$work/diff_live.txt"; fail "vibrobed diff on the live file exited $diff_rc (1 expected)"; }
grep -q "/laws/time" "$work/diff_live.txt" || { cat "$work/diff_live.txt"; fail "diff did not report the shorter /laws/time"; }

wait "$writer"; rc=$?; writer=""
[ $rc = 0 ] || { cat "$work/live.txt"; fail "the run exited $rc while read (0 expected)"; }
wait "$watcher" || { cat "$work/watch.txt"; fail "live reads with h5py"; }
watcher=""
touch "$work/done"
wait "$holder" || { cat "$work/hold.txt"; fail "the reader holding the files open"; }
holder=""

# Complete outputs: the run that was read throughout wrote what the undisturbed one wrote.
for f in probes.h5 fields.h5; do
  "$vb" diff "$work/ref/$f" "$work/live/$f" --rtol 0 --atol 0 >"$work/diff.txt" 2>&1 || { cat "$work/diff.txt"; fail "$f differs from the undisturbed run"; }
done
cmp -s "$work/ref/fields.xmf" "$work/live/fields.xmf" || fail "fields.xmf differs from the undisturbed run"
cat "$work/watch.txt" "$work/hold.txt"
echo "cli live_reading: analyze read $frames of 201 frames during the run; diff of the live file exited 1 ($(grep -c . "$work/diff_live.txt") lines); the run ended with exit 0 and outputs identical to the undisturbed run"
