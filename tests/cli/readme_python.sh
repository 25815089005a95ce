#!/usr/bin/env bash
# The README's h5py example (section "Reading results while a run writes") must run: it is
# copied out of the README and run on a short run of the mini scene in place of results/demo.
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3; [ -x "$py" ] || py=python3
awk '/^## Reading results while a run writes/{f=1} f&&/^```python/{g=1;next} g&&/^```/{exit} g' "$src/README.md" \
  > "$work/example.py"
grep -q "h5py.File(\"results/demo/probes.h5\"" "$work/example.py" || fail "no h5py example in the README: $(cat "$work/example.py")"
"$vb" run "$src/pipelines/mini/method4.yaml" -o "$work/results/demo" --set run.end_time=0.002 >"$work/run.txt" 2>&1 \
  || fail "run: $(tail -3 "$work/run.txt")"
printf '\nassert len(t) == len(h) and len(t) > 0, (len(t), len(h))\nprint("example read", len(t), "samples")\n' >>"$work/example.py"
(cd "$work" && OMP_NUM_THREADS=1 "$py" example.py) >"$work/py.txt" 2>&1 || fail "the README's h5py example fails: $(cat "$work/py.txt")"
echo "cli readme_python: $(cat "$work/py.txt")"
