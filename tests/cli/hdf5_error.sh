#!/usr/bin/env bash
# An HDF5 error (issue 14, item 8) prints one readable line naming the file and HDF5's reason;
# HDF5's whole error stack goes to run.log only. The error: resuming a run whose probes.h5 was
# replaced by something that is not HDF5.
set -u
vb="$1"; src="$2"; data="$src/tests/cli/data"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$vb" run "$data/tiny_probe.yaml" -o "$work/r" >"$work/out.txt" 2>&1 || { cat "$work/out.txt"; fail "first run"; }
echo "not an HDF5 file" >"$work/r/probes.h5"
"$vb" run --resume "$work/r" --set run.end_time=0.08 >"$work/out.txt" 2>&1
rc=$?
[ $rc = 2 ] || { cat "$work/out.txt"; fail "exit $rc (2 expected)"; }
line=$(grep "HDF5" "$work/out.txt")
[ "$(grep -c "HDF5" "$work/out.txt")" = 1 ] || { cat "$work/out.txt"; fail "the HDF5 error is not one line"; }
echo "$line" | grep -q "cannot open file '$work/r/probes.h5': file signature not found$" ||
  fail "the line does not name the file and the reason: $line"
# The stack, in run.log only: the API call at its top, the check that failed at its bottom.
grep -q "^HDF5 error stack of the error above:" "$work/r/run.log" || fail "run.log has no HDF5 error stack"
grep -q "#000: .* in H5Fopen(): unable to open file" "$work/r/run.log" || fail "run.log's stack lacks H5Fopen"
grep -q "in H5F__super_read(): file signature not found" "$work/r/run.log" || fail "run.log's stack lacks its innermost entry"
grep -q "^error: $(echo "$line" | sed 's/^run stopped: //')" "$work/r/run.log" || fail "run.log lacks the error line"
echo "cli hdf5_error: exit 2, one line: $line; run.log has the $(grep -c '^  #0' "$work/r/run.log")-entry stack"
