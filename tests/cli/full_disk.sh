#!/usr/bin/env bash
# A full disk (issue 14, item 8) ends a run with exit 2 and one readable line saying so, never a
# crash (HDF5 1.10.8 used to segfault in its shutdown on the file it could not close: exit 139).
# The disk is a 64 KiB tmpfs, so the test needs root and mount; elsewhere it is skipped (77).
set -u
vb="$1"; src="$2"; demo="$src/pipelines/demo/bouncing_ball.yaml"
work=$(mktemp -d); disk="$work/disk"; mkdir -p "$disk"
cleanup() { umount "$disk" 2>/dev/null; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
if ! mount -t tmpfs -o size=64k vibrobed_full_disk_test "$disk" 2>"$work/mount.txt"; then
  echo "SKIP: cannot mount a small tmpfs here: $(cat "$work/mount.txt")"
  exit 77
fi
py=""
for c in python3 /usr/bin/python3; do
  if command -v "$c" >/dev/null && "$c" -c "import h5py, numpy" 2>/dev/null; then py="$c"; break; fi
done

# $1: name; the rest: extra arguments. Checks exit 2, no crash, and one line per error naming
# the file and the reason, without HDF5's dump of details.
run_until_full() {
  local name="$1"; shift
  rm -rf "${disk:?}/$name"
  "$vb" run "$demo" -o "$disk/$name" --set run.end_time=20 "$@" >"$work/$name.txt" 2>&1
  local rc=$?
  [ $rc = 2 ] || { cat "$work/$name.txt"; fail "$name: exit $rc on a full disk (2 expected)"; }
  grep -q "run stopped at t = .*No space left on device (errno 28)" "$work/$name.txt" ||
    { cat "$work/$name.txt"; fail "$name: no line saying the disk is full"; }
  if grep -q "errno = \|HDF5-DIAG\|#000\|Segmentation" "$work/$name.txt"; then
    cat "$work/$name.txt"; fail "$name: HDF5's error dump or a crash on the terminal"
  fi
  rm -rf "${disk:?}/$name"
}

# 1. A checkpoint fills the disk (the run that used to end in SIGSEGV).
run_until_full checkpoint
ckpt_line=$(grep "run stopped" "$work/checkpoint.txt")

# 2. probes.h5 fills it: no checkpoints, no failure snapshot. The rows written before stay
#    readable; the one being appended when the disk filled reads NaN.
rm -rf "$disk/probes"
"$vb" run "$demo" -o "$disk/probes" --set run.end_time=20 --set run.checkpoint.every=-1 \
  --set run.failure_snapshot_every=0 >"$work/probes.txt" 2>&1
rc=$?
[ $rc = 2 ] || { cat "$work/probes.txt"; fail "probes: exit $rc on a full disk (2 expected)"; }
grep -q "run stopped at t = .*probes.h5.*No space left on device (errno 28)" "$work/probes.txt" ||
  { cat "$work/probes.txt"; fail "probes: no line saying probes.h5 could not be written"; }
grep -q "errno = \|HDF5-DIAG\|Segmentation" "$work/probes.txt" && { cat "$work/probes.txt"; fail "probes: dump or crash"; }
probe_line=$(grep "run stopped" "$work/probes.txt")
rows="(no Python with h5py here: rows not checked)"
if [ -n "$py" ]; then
  rows=$("$py" - "$disk/probes/probes.h5" <<'EOF'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    t, h = f["monitor/time"][:], f["monitor/height"][:]
n = len(t)
while n and np.isnan(t[n - 1]):
    n -= 1
assert n > 0, "no rows survived"
assert len(t) - n <= 1, f"{len(t) - n} unfinished rows"
# the probe samples every 1 ms from t = 0: tick k*100 of 1e-5 s
assert np.array_equal(t[:n], np.array([(k * 100) * 1e-5 for k in range(n)])), "times are not 0, 1 ms, ..."
assert np.isfinite(h[:n]).all(), "a kept row has no height"
print(f"{n} rows kept up to t = {t[n - 1]} s, {len(t) - n} unfinished row reads NaN")
EOF
) || fail "probes.h5 after the full disk: $rows"
fi
echo "cli full_disk: exit 2, no crash, both times one line:"
echo "  $ckpt_line"
echo "  $probe_line"
echo "  probes.h5: $rows"
