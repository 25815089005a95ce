#!/usr/bin/env bash
# framework/ includes nothing from components/ (the linker checks the rest: the framework-only
# test binary links the framework archive without the components).
set -u
src="$1"
hits=$(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]components/' "$src/framework")
if [ -n "$hits" ]; then
  echo "FAIL: framework/ includes component headers:"
  echo "$hits"
  exit 1
fi
echo "layers: framework/ includes no component header"
