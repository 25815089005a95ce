#!/usr/bin/env bash
# Command-line behaviour users rely on: exit codes, no overwrite without --overwrite, nothing
# written for an invalid pipeline, outputs that open (HDF5 + XDMF), and diff on real outputs.
set -u
vb="$1"; src="$2"; data="$src/tests/cli/data"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect_code() { local want=$1; shift; "$@" >"$work/out.txt" 2>&1; local got=$?; [ "$got" = "$want" ] || { cat "$work/out.txt"; fail "'$*' exited $got, expected $want"; }; }

# check: valid and invalid
expect_code 0 "$vb" check "$data/tiny_probe.yaml"
expect_code 2 "$vb" check "$data/unknown_key.yaml"
grep -q "unknown_key.yaml:7:5: components.shaker.frequncy: unknown key 'frequncy'; did you mean 'frequency'?" "$work/out.txt" || fail "check message: $(cat "$work/out.txt")"

# an invalid pipeline writes nothing
expect_code 2 "$vb" run "$data/unknown_key.yaml" -o "$work/never"
[ ! -e "$work/never" ] || fail "a failed validation created the results directory"
expect_code 2 "$vb" run "$data/tiny_probe.yaml" -o "$work/never" --set components.ball.restitution=1.5
[ ! -e "$work/never" ] || fail "an out-of-range value created the results directory"

# run, with progress lines and a timing table
expect_code 0 "$vb" run "$data/tiny_probe.yaml" -o "$work/a"
grep -q "^\[progress\] t = " "$work/a/run.log" || grep -q "^\[done\] " "$work/a/run.log" || fail "no progress line in run.log"
grep -q "Timing breakdown" "$work/out.txt" || fail "no timing table"
/usr/bin/python3 -c "import h5py,sys; [sys.exit(\"no pipeline attribute in \"+p) for p in sys.argv[1:] if \"pipeline\" not in h5py.File(p).attrs]" "$work/a/probes.h5" "$work/a/fields.h5" || fail "resolved pipeline not stored in every output file"
for f in pipeline.yaml probes.h5 fields.h5 fields.xmf run.log; do [ -s "$work/a/$f" ] || fail "missing $f"; done
grep -q 'TimeType="List"\|Time ' "$work/a/fields.xmf" || fail "fields.xmf has no time information"

# the results directory is never replaced silently
expect_code 2 "$vb" run "$data/tiny_probe.yaml" -o "$work/a"
grep -q "already exists" "$work/out.txt" || fail "no 'already exists' message"
expect_code 0 "$vb" run "$data/tiny_probe.yaml" -o "$work/a" --overwrite

# the stored resolved pipeline runs again and gives identical probes
expect_code 0 "$vb" run "$work/a/pipeline.yaml" -o "$work/b"
expect_code 0 "$vb" diff "$work/a/probes.h5" "$work/b/probes.h5" --rtol 0 --atol 0
expect_code 0 "$vb" diff "$work/a/fields.h5" "$work/b/fields.h5"

# a changed input is caught by diff, with the worst mismatch and its time
expect_code 0 "$vb" run "$data/tiny_probe.yaml" -o "$work/c" --set components.ball.restitution=0.5
expect_code 1 "$vb" diff "$work/a/probes.h5" "$work/c/probes.h5" --rtol 1e-12
grep -qi "time" "$work/out.txt" || fail "diff report does not give the time of the worst mismatch: $(cat "$work/out.txt")"
expect_code 2 "$vb" diff "$work/a/probes.h5" "$work/nothere.h5"

# graph
expect_code 0 "$vb" graph "$data/tiny_probe.yaml"
grep -q "ball \[demo/bouncing_ball\] dt = 1e-05 s" "$work/out.txt" || fail "graph text"
expect_code 0 "$vb" graph "$data/tiny_probe.yaml" --dot
grep -q '"ball" -> "monitor"' "$work/out.txt" || fail "graph dot"
echo "cli run_and_outputs: all checks passed"
