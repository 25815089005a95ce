#!/usr/bin/env bash
# The README's pipeline example (section "Pipelines") must validate: it is copied out of the
# README, its `extend` pointed at the shipped paper scene, and checked with `vibrobed check`.
set -eu
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
awk '/^## Pipelines/{f=1} f&&/^```yaml/{g=1;next} g&&/^```/{exit} g' "$src/README.md" \
  | sed "s#^extend: ../paper/scene.yaml#extend: $src/pipelines/paper/scene.yaml#" > "$work/example.yaml"
grep -q "^components:" "$work/example.yaml" || { echo "FAIL: no yaml example found in README section Pipelines"; exit 1; }
if ! "$vb" check "$work/example.yaml" > "$work/check.log" 2>&1; then
  echo "FAIL: the README's pipeline example does not validate:"; cat "$work/check.log"; exit 1
fi
echo "cli readme_example: the README's pipeline example validates ($(tail -1 "$work/check.log"))"
