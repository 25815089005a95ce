#!/usr/bin/env bash
# Regenerates the stored references after a deliberate change of the physics:
#   bash tests/regression/regenerate.sh build/vibrobed
# then review `git diff --stat tests/regression/reference` and say in the commit why they changed.
set -eu
here="$(cd "$(dirname "$0")" && pwd)"; src="$(cd "$here/../.." && pwd)"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
bash "$here/run_methods.sh" "$1" "$src" "$tmp"
for m in method1 method1o method2 method3 method4 method4o; do cp "$tmp/$m.h5" "$here/reference/$m.h5"; done
echo "references regenerated in $here/reference"
