#!/usr/bin/env bash
# `vibrobed graph` of a pipeline whose packings are still to be poured (issue 14, item 8): like
# `vibrobed check` it builds them from their declared stand-ins, says so on stderr, and prints
# the same graph as with real packing files in their place; a packing without a stand-in is
# still an error.
set -u
vb="$1"; src="$2"; m4="$src/pipelines/paper/method4.yaml"; packings="$src/pipelines/mini/packings"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$vb" graph "$m4" >"$work/stand_in.txt" 2>"$work/stand_in.err" || { cat "$work/stand_in.err"; fail "graph with stand-ins"; }
if [ ! -e "$src/results/paper_pour_bed/bed.h5" ]; then
  grep -q "components.bed.file: particle file .* does not exist yet; checked with its stand_in (2000 particles)" "$work/stand_in.err" ||
    { cat "$work/stand_in.err"; fail "no warning about the bed's stand-in"; }
fi
grep -q "dem \[particles/dem\] dt = 1e-06 s, 100x per macro step" "$work/stand_in.txt" || { cat "$work/stand_in.txt"; fail "graph text"; }
# The reference: real packing files (the mini scene's) where the pours will put theirs.
"$vb" graph "$m4" --set components.bed.file="$packings/bed.csv" --set components.distributor.file="$packings/distributor.csv" \
  >"$work/files.txt" 2>"$work/files.err" || { cat "$work/files.err"; fail "graph with packing files"; }
[ -s "$work/files.err" ] && { cat "$work/files.err"; fail "warnings with real packing files"; }
cmp -s "$work/stand_in.txt" "$work/files.txt" || { diff "$work/files.txt" "$work/stand_in.txt"; fail "the graph depends on the stand-ins"; }
# DOT on stdout only, so it can be piped into Graphviz.
"$vb" graph "$m4" --dot >"$work/dot.txt" 2>/dev/null || fail "graph --dot"
[ "$(head -1 "$work/dot.txt")" = "digraph coupling {" ] || { head -3 "$work/dot.txt"; fail "--dot output does not start with the digraph"; }
grep -q "warning" "$work/dot.txt" && fail "a warning in the DOT output"
# No stand-in declared: no graph.
"$vb" graph "$src/pipelines/mini/method4.yaml" --set components.bed.file="$work/none.csv" >"$work/none.txt" 2>&1
rc=$?
[ $rc = 2 ] && grep -q "components.bed.file: particle file '$work/none.csv' not found" "$work/none.txt" ||
  { cat "$work/none.txt"; fail "a missing packing without stand-in: exit $rc"; }
echo "cli graph_stand_ins: $(grep -c '^  [0-9]*\. ' "$work/stand_in.txt") components in order, identical to the graph with packing files; DOT clean; a packing without stand-in still refused"
