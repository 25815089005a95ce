#!/usr/bin/env bash
# The tests of the Python package python/vibrobed (test_*.py, unittest), run by CTest with an
# interpreter that has h5py, numpy and matplotlib: `python3` first, then Debian's
# /usr/bin/python3 (a python3 earlier on PATH, e.g. pyenv's, may lack them). Exit 77 (skipped)
# where neither has them.
set -u
vb="$1"; src="$2"
for py in python3 /usr/bin/python3; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c 'import h5py, numpy, matplotlib' >/dev/null 2>&1; then
    export VIBROBED_BINARY="$vb" VIBROBED_SOURCE_DIR="$src" PYTHONPATH="$src/python${PYTHONPATH:+:$PYTHONPATH}"
    export PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg MPLCONFIGDIR="${TMPDIR:-/tmp}/vibrobed-mpl-$$"
    trap 'rm -rf "$MPLCONFIGDIR"' EXIT
    echo "python: $(command -v "$py") ($("$py" --version 2>&1))"
    "$py" -m unittest discover -s "$src/tests/python" -p 'test_*.py' -v
    exit $?
  fi
done
echo "SKIP: no python3 with h5py, numpy and matplotlib (Debian: python3-h5py python3-numpy python3-matplotlib)"
exit 77
