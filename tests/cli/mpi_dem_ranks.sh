#!/usr/bin/env bash
# The DEM over ranks (issue 13), as MFiX-Exa checks a split: the same DEM-only run on 1, 2 and 3
# ranks (tests/cli/data/dem_ranks.yaml: 300 beads on a vibrating floor, 1000 steps, probes of the
# DEM's scalars and of particle reductions, particle snapshots, the final packing) must give the
# same probes to the bit, and a run over ranks must write one set of outputs, the root's.
#   bash tests/cli/mpi_dem_ranks.sh build/vibrobed .
# Exit 0: passed; 1: failed (says what); 77: mpirun cannot start 3 processes here.
set -u
vb="$1"; src="$2"; pipeline="$src/tests/cli/data/dem_ranks.yaml"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# Root in CI containers: Open MPI refuses root unless told; --oversubscribe for 2-core machines.
# One thread per rank: results are deterministic for a fixed thread count, and the comparison
# is between rank counts.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
on() { local n=$1; shift; timeout 180 mpirun --allow-run-as-root --oversubscribe -np "$n" "$@"; }
if ! on 3 "$vb" --version >"$work/probe.txt" 2>&1; then
  echo "SKIPPED: mpirun cannot start 3 processes here:"; cat "$work/probe.txt"; exit 77
fi
count() { grep -cF -- "$1" "$2"; }
# What a run wrote, less the names that carry its tick counts (checkpoints).
listing() { (cd "$1" && find . -type f ! -path './checkpoints/*' | sort); }

"$vb" run "$pipeline" -o "$work/r1" >"$work/r1.txt" 2>&1 || { cat "$work/r1.txt"; fail "the run on 1 rank exited $?"; }
for n in 2 3; do
  on "$n" "$vb" run "$pipeline" -o "$work/r$n" >"$work/r$n.txt" 2>&1
  code=$?
  [ "$code" != 124 ] || { cat "$work/r$n.txt"; fail "$n ranks: mpirun hung (killed after 180 s)"; }
  [ "$code" = 0 ] || { cat "$work/r$n.txt"; fail "$n ranks: exited $code"; }
  # One set of outputs: one header, one [done] line and one timing table, on the terminal and
  # in run.log, and the files of the run on one rank, no more.
  for log in "$work/r$n.txt" "$work/r$n/run.log"; do
    [ "$(count "(ranks: $n, threads per rank: 1)" "$log")" = 1 ] || { cat "$log"; fail "$n ranks: $log does not say 'ranks: $n' once"; }
    [ "$(count "[done]" "$log")" = 1 ] || { cat "$log"; fail "$n ranks: $log has not one [done] line"; }
    [ "$(count "Timing breakdown over $n ranks" "$log")" = 1 ] || { cat "$log"; fail "$n ranks: $log has not one timing table"; }
  done
  [ "$(listing "$work/r1")" = "$(listing "$work/r$n")" ] ||
    fail "$n ranks wrote other files than 1 rank: $(diff <(listing "$work/r1") <(listing "$work/r$n"))"
  [ -n "$(ls "$work/r$n/checkpoints")" ] || fail "$n ranks: no checkpoint"
  # The same numbers to the bit (zero tolerances: |a - b| <= 0, and NaN never agrees).
  for f in probes.h5 particles.h5; do
    "$vb" diff "$work/r1/$f" "$work/r$n/$f" --rtol 0 --atol 0 >"$work/diff.txt" ||
      { cat "$work/diff.txt"; fail "$n ranks: $f differs from the run on 1 rank"; }
  done
  cmp -s "$work/r1/final.csv" "$work/r$n/final.csv" || fail "$n ranks: the final packing differs from the run on 1 rank"
  cmp -s "$work/r1/particles.dump" "$work/r$n/particles.dump" || fail "$n ranks: the LAMMPS dump differs from the run on 1 rank"
  # The checkpoints too: the whole DEM state gathered in the one order a single rank has.
  last=$(ls "$work/r1/checkpoints" | tail -1)
  "$vb" diff "$work/r1/checkpoints/$last" "$work/r$n/checkpoints/$last" --rtol 0 --atol 0 >"$work/diff.txt" ||
    { cat "$work/diff.txt"; fail "$n ranks: checkpoint $last differs from the run on 1 rank"; }
done

# A checkpoint restarts on another rank count, bitwise: the 3-rank run's first checkpoint
# resumed on 2 ranks, the 1-rank run's on 3, each must end as the uninterrupted 1-rank run.
for pair in "3 2" "1 3"; do
  set -- $pair
  from=$1 to=$2
  rm -rf "$work/re"; cp -r "$work/r$from" "$work/re"
  ls "$work/re/checkpoints" | tail -n +2 | while read -r c; do rm "$work/re/checkpoints/$c"; done
  on "$to" "$vb" run --resume "$work/re" >"$work/re.txt" 2>&1 || { cat "$work/re.txt"; fail "resuming a $from-rank run on $to ranks exited $?"; }
  for f in probes.h5 particles.h5; do
    "$vb" diff "$work/r1/$f" "$work/re/$f" --rtol 0 --atol 0 >"$work/diff.txt" ||
      { cat "$work/diff.txt"; fail "a $from-rank run resumed on $to ranks: $f differs from the uninterrupted run"; }
  done
done

# The mini scene's DEM shaken as Method 2 shakes it (tests/cli/data/dem_ranks_distributor.yaml):
# 2616 prescribed particles on every rank, walls, a bed of 4356 over slabs that follow it.
d="$src/tests/cli/data/dem_ranks_distributor.yaml"
"$vb" run "$d" -o "$work/d1" >"$work/d1.txt" 2>&1 || { cat "$work/d1.txt"; fail "the distributor scene on 1 rank exited $?"; }
on 3 "$vb" run "$d" -o "$work/d3" >"$work/d3.txt" 2>&1 || { cat "$work/d3.txt"; fail "the distributor scene on 3 ranks exited $?"; }
for f in probes.h5 particles.h5; do
  "$vb" diff "$work/d1/$f" "$work/d3/$f" --rtol 0 --atol 0 >"$work/diff.txt" ||
    { cat "$work/diff.txt"; fail "the distributor scene on 3 ranks: $f differs from 1 rank"; }
done
# The same on a 2 x 2 grid of boxes (columns along x, each cut along z at its own height).
on 4 "$vb" run "$d" -o "$work/d4" --set "components.dem.rank_grid=[2,2]" >"$work/d4.txt" 2>&1 ||
  { cat "$work/d4.txt"; fail "the distributor scene on 2 x 2 ranks exited $?"; }
for f in probes.h5 particles.h5; do
  "$vb" diff "$work/d1/$f" "$work/d4/$f" --rtol 0 --atol 0 >"$work/diff.txt" ||
    { cat "$work/diff.txt"; fail "the distributor scene on 2 x 2 ranks: $f differs from 1 rank"; }
done
# A grid that does not make the rank count: the key named, once, exit 2.
on 2 "$vb" run "$d" -o "$work/bad" --set "components.dem.rank_grid=[2,2]" >"$work/bad.txt" 2>&1; code=$?
[ "$code" = 2 ] || { cat "$work/bad.txt"; fail "rank_grid 2 x 2 on 2 ranks: exit $code, not 2"; }
[ "$(count "components.dem.rank_grid: 2 x 2 subdomains for a run over 2 ranks" "$work/bad.txt")" = 1 ] ||
  { cat "$work/bad.txt"; fail "rank_grid 2 x 2 on 2 ranks: the error does not name the key once"; }
# A failure that one rank sees (a bead launched out of the top of the domain by a floor shaken
# at Gamma 32) stops every rank as one rank stops: the message once, exit 2, and the failure
# checkpoint, the same file as the one-rank run's.
fails() { "$@" --set components.shaker.amplitude=0.004 --set run.end_time=0.05; }
fails "$vb" run "$pipeline" -o "$work/f1" >"$work/f1.txt" 2>&1; code=$?
[ "$code" = 2 ] || { cat "$work/f1.txt"; fail "the escaping bead on 1 rank: exit $code, not 2"; }
fails on 2 "$vb" run "$pipeline" -o "$work/f2" >"$work/f2.txt" 2>&1; code=$?
[ "$code" = 2 ] || { cat "$work/f2.txt"; fail "the escaping bead on 2 ranks: exit $code, not 2"; }
[ "$(count "left the domain box" "$work/f2.txt")" = 1 ] || { cat "$work/f2.txt"; fail "2 ranks: the failure is not reported once"; }
c1=$(ls "$work/f1/checkpoints" | grep before_failure); c2=$(ls "$work/f2/checkpoints" | grep before_failure)
[ -n "$c2" ] && [ "$c1" = "$c2" ] || fail "2 ranks: failure checkpoint '$c2', one rank wrote '$c1'"
"$vb" diff "$work/f1/checkpoints/$c1" "$work/f2/checkpoints/$c2" --rtol 0 --atol 0 >"$work/diff.txt" ||
  { cat "$work/diff.txt"; fail "2 ranks: the failure checkpoint differs from one rank's"; }

# With no reader of the whole particle set, each rank keeps only its share of it between the
# ticks a measure of the whole set is read: the beads' floor contacts, read every 0.1 ms while they
# pour (against the energy's 2 ms), are the one-rank counts on 2 ranks, to the bit.
cat >"$work/walls.yaml" <<EOF2
extend: $src/tests/cli/data/dem_ranks.yaml
run: {end_time: 0.004}
components:
  state: {quantities: {com_z: ~, rms_v: ~, height_p90: ~}, every: 2.0e-3}
  snap: ~
  final: ~
  walls_probe:
    type: probe/scalar_series
    every: 1.0e-4
    quantities: {floor: {data: particles.wall_contacts.box.floor_contacts, units: "1"}}
EOF2
"$vb" run "$work/walls.yaml" -o "$work/wl1" >"$work/wl1.txt" 2>&1 || { cat "$work/wl1.txt"; fail "the wall-contact scene on 1 rank exited $?"; }
on 2 "$vb" run "$work/walls.yaml" -o "$work/wl2" >"$work/wl2.txt" 2>&1 || { cat "$work/wl2.txt"; fail "the wall-contact scene on 2 ranks exited $?"; }
"$vb" diff "$work/wl1/probes.h5" "$work/wl2/probes.h5" --rtol 0 --atol 0 >"$work/diff.txt" ||
  { cat "$work/diff.txt"; fail "2 ranks: the floor contacts differ from one rank's"; }

# The fault injector's NaN force on particle 3 (hard case 7, tests/hard/nan_injection.sh) over 2
# ranks: the rank that owns it names it, every rank stops at the same step (exit 2, one message),
# and the failure checkpoint is the one-rank run's file.
nanrun() { "$@" "$src/tests/hard/data/nan_force.yaml" --set run.end_time=0.006; }
nanrun "$vb" run -o "$work/n1" >"$work/n1.txt" 2>&1; code=$?
[ "$code" = 2 ] || { cat "$work/n1.txt"; fail "the NaN force on 1 rank: exit $code, not 2"; }
nanrun on 2 "$vb" run -o "$work/n2" >"$work/n2.txt" 2>&1; code=$?
[ "$code" = 2 ] || { cat "$work/n2.txt"; fail "the NaN force on 2 ranks: exit $code, not 2"; }
[ "$(count "non-finite external force (0, 0, nan) N on particle 3 at t = 0.00499 s" "$work/n2.txt")" = 1 ] ||
  { cat "$work/n2.txt"; fail "2 ranks: the NaN force is not reported once, naming particle 3"; }
[ -f "$work/n2/checkpoints/before_failure_000000000000499.h5" ] || fail "2 ranks: no failure checkpoint for the NaN force"
"$vb" diff "$work/n1/checkpoints/before_failure_000000000000499.h5" "$work/n2/checkpoints/before_failure_000000000000499.h5" \
  --rtol 0 --atol 0 >"$work/diff.txt" || { cat "$work/diff.txt"; fail "2 ranks: the NaN force's failure checkpoint differs from one rank's"; }

echo "cli mpi_dem_ranks: a failure seen by one rank (an escaping bead, a NaN fluid force) stops all with one message and the failure checkpoint; 1, 2 and 3 ranks give the same probes, snapshots, packing and checkpoints, written once; checkpoints restart on other rank counts; the shaken distributor scene agrees on 3 ranks and on 2 x 2; a bad rank_grid is named"
