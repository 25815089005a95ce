#!/usr/bin/env bash
# `mpirun -np 2 vibrobed run` is one run over two ranks (issue 13). Checked here without the DEM,
# so it holds whatever the DEM's decomposition does (tests/cli/mpi_dem_ranks.sh checks that):
#   - a gas pipeline runs (the gas whole on every rank) and gives the one-rank run's probes and
#     fields to the bit;
#   - a results directory that exists is refused for every rank by the root's verdict;
#   - a run writes one set of outputs (the root's), says its ranks, times them (min/mean/max),
#     and records what a single-rank run records;
#   - a failure that one rank alone meets stops every rank, names the rank, and writes no failure
#     checkpoint (not over ranks for now).
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# Root in CI containers: Open MPI refuses root unless told; --oversubscribe for 2-core machines.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
on_two() { timeout 180 mpirun --allow-run-as-root --oversubscribe -np 2 "$@"; }
# A machine where mpirun itself cannot start two processes (no MPI runtime, a sandbox without
# shared memory or loopback) cannot run this test: report it as skipped (exit 77), not passed.
if ! on_two "$vb" --version >"$work/probe.txt" 2>&1; then
  echo "SKIPPED: mpirun cannot start 2 processes here:"; cat "$work/probe.txt"; exit 77
fi
# Runs "$@" over two ranks into $work/<name>.txt; its exit code in $code (124: it hung).
run_two() { local name=$1; shift; on_two "$vb" run "$@" >"$work/$name.txt" 2>&1; code=$?; [ "$code" != 124 ] || { cat "$work/$name.txt"; fail "$name: mpirun hung (killed after 180 s)"; }; }
count() { grep -cF -- "$1" "$2"; }

# 1. A coupled run over ranks: the DEM and the coupling split (each rank its particles, the grid
#    sums added over ranks), the gas whole on every rank. 30 gas steps and 300 DEM steps of mini
#    Method 4 (moving side walls, the gas, the coupling, the grid probes) on 2 and 3 ranks agree
#    with the one-rank run within rtol 1e-6 (issue 13's criterion; only the rounding of the sums
#    over ranks differs, about 1e-16 here). The note on the gas is printed once.
#    The probes and fields are recorded every 5 gas steps (the scene's own intervals are longer
#    than the run).
often=(--set run.end_time=0.003 --set components.monitors.every=0.0005 --set components.frames.every=0.0005
       --set components.fields.every=0.0005)
"$vb" run "$src/pipelines/mini/method4.yaml" -o "$work/gas1" "${often[@]}" >"$work/gas1.txt" 2>&1 ||
  { cat "$work/gas1.txt"; fail "mini method 4 on one rank exited $?"; }
run_two gas "$src/pipelines/mini/method4.yaml" -o "$work/gas" "${often[@]}"
[ "$code" = 0 ] || { cat "$work/gas.txt"; fail "a gas pipeline over 2 ranks exited $code"; }
[ "$(count "components (the gas unless its solver.decomposition splits it, the grid's probes) run whole on every rank" "$work/gas.txt")" = 1 ] ||
  { cat "$work/gas.txt"; fail "the note on the replicated gas is not printed exactly once"; }
timeout 180 mpirun --allow-run-as-root --oversubscribe -np 3 "$vb" run "$src/pipelines/mini/method4.yaml" -o "$work/gas3" \
  "${often[@]}" >"$work/gas3.txt" 2>&1 || { cat "$work/gas3.txt"; fail "a gas pipeline over 3 ranks exited $?"; }
for n in gas gas3; do
  for f in probes.h5 fields.h5; do
    "$vb" diff "$work/gas1/$f" "$work/$n/$f" --rtol 1e-6 --atol 0 >"$work/diff.txt" ||
      { cat "$work/diff.txt"; fail "mini method 4 over ranks ($n): $f differs from the run on 1 rank by more than rtol 1e-6"; }
  done
done

# Every other method over 2 ranks, 20 gas steps (issue 13's check): the oscillating gravity
# (1), the moving distributor (2), the DEM-only plate with the distributor left out of the
# contact search (3), the porous zone (3), the oscillating inlet (4o).
for m in method1 method2 method3 method3_porous method4o; do
  "$vb" run "$src/pipelines/mini/$m.yaml" -o "$work/$m.1" --set run.end_time=0.002 >"$work/$m.1.txt" 2>&1 ||
    { cat "$work/$m.1.txt"; fail "mini $m on one rank exited $?"; }
  run_two "$m.2" "$src/pipelines/mini/$m.yaml" -o "$work/$m.2" --set run.end_time=0.002
  [ "$code" = 0 ] || { cat "$work/$m.2.txt"; fail "mini $m over 2 ranks exited $code"; }
  for f in probes.h5 fields.h5; do
    "$vb" diff "$work/$m.1/$f" "$work/$m.2/$f" --rtol 1e-6 --atol 0 >"$work/diff.txt" ||
      { cat "$work/diff.txt"; fail "mini $m over 2 ranks: $f differs from the run on 1 rank by more than rtol 1e-6"; }
  done
done

# Between the ticks the bed's energy is read, each rank holds only its share of the particles; a
# measure taken from the whole set read at other ticks (the wall contacts, every 0.5 ms here
# against the monitors' 5 ms) has the whole set gathered for it: mini Method 4 on 2 ranks gives the
# one-rank contact counts of the box's floor and the plate's walls.
wallp=(--set run.end_time=0.003 --set components.wallp.type=probe/scalar_series --set components.wallp.every=0.0005
       --set components.wallp.quantities.box_floor.data=particles.wall_contacts.box.floor_contacts
       --set 'components.wallp.quantities.box_floor.units="1"'
       --set components.wallp.quantities.plate_side.data=particles.wall_contacts.plate.side_contacts
       --set 'components.wallp.quantities.plate_side.units="1"')
"$vb" run "$src/pipelines/mini/method4.yaml" -o "$work/w1" "${wallp[@]}" >"$work/w1.txt" 2>&1 || { cat "$work/w1.txt"; fail "mini method 4 with wall contacts on one rank exited $?"; }
run_two w2 "$src/pipelines/mini/method4.yaml" -o "$work/w2" "${wallp[@]}"
[ "$code" = 0 ] || { cat "$work/w2.txt"; fail "mini method 4 with wall contacts over 2 ranks exited $code"; }
"$vb" diff "$work/w1/probes.h5" "$work/w2/probes.h5" --rtol 1e-6 --atol 0 >"$work/diff.txt" ||
  { cat "$work/diff.txt"; fail "mini method 4 over 2 ranks: the wall contacts differ from the run on 1 rank"; }

# The coupling and the DEM over ranks pass only each rank's share of the particles and forces
# where nothing else reads them (the runs above). A probe that reads every particle's state and
# fluid force makes them send the whole set to every rank instead: mini Method 4 with full particle
# snapshots (fluid forces, contacts, angular velocities) and particle reductions on 2 ranks gives
# the one-rank snapshots and probes within rtol 1e-6.
pm="$src/tests/cli/data/particles_mini.yaml"
"$vb" run "$pm" -o "$work/pm1" --set run.end_time=0.002 >"$work/pm1.txt" 2>&1 || { cat "$work/pm1.txt"; fail "particles_mini on one rank exited $?"; }
run_two pm2 "$pm" -o "$work/pm2" --set run.end_time=0.002
[ "$code" = 0 ] || { cat "$work/pm2.txt"; fail "particles_mini over 2 ranks exited $code"; }
for f in probes.h5 particles.h5 upper.h5 distributor_half.h5; do
  "$vb" diff "$work/pm1/$f" "$work/pm2/$f" --rtol 1e-6 --atol 1e-300 >"$work/diff.txt" ||
    { cat "$work/diff.txt"; fail "particles_mini over 2 ranks: $f differs from the run on 1 rank by more than rtol 1e-6"; }
done

# A pipeline of test components: a value each step and a probe that records it.
cat >"$work/node.yaml" <<'EOF'
run: {end_time: 0.05, progress_interval: 100}
components:
  node: {type: test/node, dt: 0.001, writes: [x]}
  record: {type: probe/scalar_series, every: 0.001, quantities: {x: {data: x, units: "1"}}}
EOF

# 2. The root looks at the results directory; every rank gets its verdict.
mkdir "$work/exists" && touch "$work/exists/mine"
run_two exists "$work/node.yaml" -o "$work/exists"
[ "$code" != 0 ] || fail "a run over 2 ranks replaced an existing results directory"
[ "$(count "already exists" "$work/exists.txt")" = 1 ] || { cat "$work/exists.txt"; fail "'already exists' not printed exactly once"; }
[ -e "$work/exists/mine" ] || fail "the existing results directory was touched"

# 3. One run, one set of outputs, the same probes as on one rank.
"$vb" run "$work/node.yaml" -o "$work/one" >"$work/one.txt" 2>&1 || { cat "$work/one.txt"; fail "the run on one rank exited $?"; }
grep -q "(ranks: 1, threads per rank: 1)" "$work/one/run.log" || fail "run.log on one rank lacks 'ranks: 1, threads per rank: 1'"
run_two two "$work/node.yaml" -o "$work/two"
[ "$code" = 0 ] || { cat "$work/two.txt"; fail "the run over 2 ranks exited $code"; }
for log in "$work/two.txt" "$work/two/run.log"; do
  [ "$(count "(ranks: 2, threads per rank: 1)" "$log")" = 1 ] || { cat "$log"; fail "$log does not say 'ranks: 2, threads per rank: 1' once"; }
  [ "$(count "[done]" "$log")" = 1 ] || { cat "$log"; fail "$log has not one [done] line"; }
  [ "$(count "Timing breakdown over 2 ranks" "$log")" = 1 ] || { cat "$log"; fail "$log has not one timing table over 2 ranks"; }
done
grep -q "^component  *type  *calls  *min s  *mean s  *max s " "$work/two.txt" || { cat "$work/two.txt"; fail "no min/mean/max columns"; }
grep -q "^record  *probe/scalar_series  *51  *[0-9.]*  *[0-9.]*  *[0-9.]* " "$work/two.txt" || fail "no min/mean/max row for the probe"
[ "$(cd "$work/one" && ls -R | grep -v '^checkpoint_')" = "$(cd "$work/two" && ls -R | grep -v '^checkpoint_')" ] ||
  fail "the outputs over 2 ranks differ from those on one: $(ls -R "$work/two")"
"$vb" diff "$work/one/probes.h5" "$work/two/probes.h5" --rtol 0 --atol 0 >"$work/diff.txt" ||
  { cat "$work/diff.txt"; fail "probes over 2 ranks differ from those on one"; }

# 4. A failure on rank 1 alone stops both ranks.
"$vb" run "$work/node.yaml" -o "$work/rank0" --set components.node.fail_at=0.02 --set components.node.fail_rank=1 \
  >"$work/rank0.txt" 2>&1 || { cat "$work/rank0.txt"; fail "fail_rank 1 failed a run on one rank (rank 0)"; }
run_two fails "$work/node.yaml" -o "$work/fails" --set components.node.fail_at=0.02 --set components.node.fail_rank=1
[ "$code" != 0 ] || { cat "$work/fails.txt"; fail "a run whose rank 1 failed exited 0"; }
[ "$(count "run stopped (rank 1) at t = 0.019 s: component 'node' (test/node) failed in its step from t = 0.019 s to t = 0.02 s: the failure asked for by fail_at" "$work/fails.txt")" = 1 ] ||
  { cat "$work/fails.txt"; fail "rank 1's failure is not printed exactly once"; }
! grep -q "run stopped (rank 0)" "$work/fails.txt" || { cat "$work/fails.txt"; fail "rank 0 reported a failure of its own"; }
! ls "$work/fails/checkpoints" 2>/dev/null | grep -q before_failure || fail "a failure checkpoint was written over ranks"
echo "cli mpi_run: coupled runs over ranks (mini Methods 1-4o, and with particle snapshots reading every force) agree with the one-rank runs within rtol 1e-6, directory verdict shared, one set of outputs, a one-rank failure stops both"
