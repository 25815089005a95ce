#!/usr/bin/env bash
# The gas split over ranks (issue 13; components/gas/rank_slabs.hpp): `solver.decomposition:
# z_slabs` gives each rank a slab of cells along z to assemble and solve, `x_slabs` one along x,
# `boxes` a box of a grid along x and z (as the DEM cuts its box; the rows then numbered box by
# box).
#   - Mini Method 4 (the gas, the coupling, the DEM, moving side walls), 20 gas steps with its
#     probes and fields every 5 gas steps: on 2 and 3 ranks within rtol 1e-6 of one rank (issue
#     13's criterion for a coupled run), and on one rank within rtol 1e-6 of the whole gas
#     (decomposition: none, the same PFMG), since the split solvers are the same algorithms (Jacobi
#     BiCGSTAB for the momentum, PFMG for the pressure) and differ only in the order of their sums.
#   - The split is real: the log says so once, and the probes over ranks are not those of one rank
#     to the bit (the sums over ranks round differently).
#   - A checkpoint of a 2-rank run resumes on 3 ranks.
#   - More ranks than cell layers along z: the ranks past them hold no rows.
#   - x_slabs: the same scene on 1, 2 and 3 ranks within rtol 1e-6 of the whole gas, split for
#     real, and a 2-rank checkpoint resumed on 3 ranks.
#   - boxes: 2 x 2 on 4 ranks and 3 x 2 on 6 within rtol 1e-6 of the whole gas, split for real,
#     and a 4-rank checkpoint resumed on 2 ranks.
#   - The solid volume of the void fraction goes to the windows that read it (the porous
#     distributor's chain too), or to every rank where something else reads it.
#   - The fields are current after a step only where they are read (VIBROBED_GAS_POISON_STALE
#     below): the window, the coupling's read box about the rank's particles, whole at the
#     probes' ticks and the checkpoints; the log's gas line says how many steps ended whole.
#   - hypre's Struct BiCGSTAB for the momentum (solver.momentum_solver: hypre_bicgstab) split the
#     same ways, periodic axes included.
#   - Bad input: z_slabs with the multigrid pressure solve is refused, naming the file and key;
#     x_slabs with a periodic x too, and rank grids that do not fit.
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# agree REFERENCE RUN WHAT: probes.h5 and fields.h5 of RUN within rtol 1e-6 of REFERENCE's.
agree() {
  for f in probes.h5 fields.h5; do
    "$vb" diff "$work/$1/$f" "$work/$2/$f" --rtol 1e-6 --atol 0 >"$work/diff.txt" ||
      { cat "$work/diff.txt"; fail "$3: $f differs from the reference by more than rtol 1e-6"; }
  done
}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
# Where the gas is split, a step ends with the fields current on each rank's window and on the
# cells about its particles (the coupling's read box), whole only where something reads them
# whole (the probes' ticks, checkpoints). Everything else is set to NaN here, so that any read of
# it shows as a non-finite force or field; the results are the same to the bit without it. (A
# read box of the particles' cells alone, without the interpolation's stencil, stops mini
# Method 4 on 3 ranks at t = 0 with a NaN fluid force.)
export VIBROBED_GAS_POISON_STALE=1
on() { local n=$1; shift; timeout 180 mpirun --allow-run-as-root --oversubscribe -np "$n" -x VIBROBED_GAS_POISON_STALE "$@"; }
if ! on 2 "$vb" --version >"$work/probe.txt" 2>&1; then
  echo "SKIPPED: mpirun cannot start 2 processes here:"; cat "$work/probe.txt"; exit 77
fi
m4="$src/pipelines/mini/method4.yaml"
common=(--set run.end_time=0.002 --set components.gas.solver.pressure_solver=pfmg
        --set components.monitors.every=0.0005 --set components.frames.every=0.0005 --set components.fields.every=0.0005)
slabs=("${common[@]}" --set components.gas.solver.decomposition=z_slabs --set run.checkpoint.every=0.001)

"$vb" run "$m4" -o "$work/whole" "${common[@]}" >"$work/whole.txt" 2>&1 || { cat "$work/whole.txt"; fail "mini method 4 (whole gas) exited $?"; }
"$vb" run "$m4" -o "$work/s1" "${slabs[@]}" >"$work/s1.txt" 2>&1 || { cat "$work/s1.txt"; fail "mini method 4 in z-slabs on one rank exited $?"; }
agree whole s1 "z-slabs on one rank against the whole gas"
for n in 2 3; do
  on "$n" "$vb" run "$m4" -o "$work/s$n" "${slabs[@]}" >"$work/s$n.txt" 2>&1; code=$?
  [ "$code" = 0 ] || { cat "$work/s$n.txt"; fail "mini method 4 in z-slabs over $n ranks exited $code"; }
  [ "$(grep -cF "the gas is split over $n of the $n ranks in slabs along z" "$work/s$n.txt")" = 1 ] ||
    { cat "$work/s$n.txt"; fail "over $n ranks the log does not say once that the gas is split"; }
  agree s1 "s$n" "z-slabs over $n ranks against one rank"
  ! "$vb" diff "$work/s1/fields.h5" "$work/s$n/fields.h5" --rtol 0 --atol 0 >/dev/null ||
    fail "z-slabs over $n ranks gave one rank's fields to the bit: was the gas split at all?"
done

# A checkpoint of the split gas restarts on another rank count: the 2-rank run's first
# checkpoint (t = 1 ms) resumed on 3 ranks ends within rtol 1e-6 of the uninterrupted 1-rank run
# (the gas's state is whole in the checkpoint, whatever the split).
rm -rf "$work/re"; cp -r "$work/s2" "$work/re"
ls "$work/re/checkpoints" | tail -n +2 | while read -r c; do rm "$work/re/checkpoints/$c"; done
[ "$(ls "$work/re/checkpoints" | wc -l)" = 1 ] || fail "the 2-rank run left no checkpoint to resume"
on 3 "$vb" run --resume "$work/re" >"$work/re.txt" 2>&1 || { cat "$work/re.txt"; fail "resuming the 2-rank z-slab run on 3 ranks exited $?"; }
agree s1 re "the 2-rank z-slab run resumed on 3 ranks against one rank"

# More ranks than cell layers: a gas alone on 2 layers over 3 ranks takes 2 slabs, the third rank
# holds no rows (and no hypre box) and waits in the gas's reductions; within rtol 1e-6 of one rank.
cat >"$work/gas.yaml" <<'EOF'
run: {end_time: 0.001, progress_interval: 100}
components:
  gravity: {type: gravity/constant, acceleration: [0.0, 0.0, -9.81]}
  inlet: {type: inlet/velocity, superficial_velocity: 0.30}
  gas:
    type: gas/vans
    dt: 1.0e-4
    grid: {lo: [0.0, 0.0, 0.0], hi: [0.02, 0.004, 0.004], cells: [10, 2, 2]}
    inlet: inlet
    solver: {pressure_solver: pfmg, decomposition: z_slabs}
  fields: {type: probe/field_snapshot, every: 0.0005, fields: [gas.pressure, gas.velocity]}
EOF
"$vb" run "$work/gas.yaml" -o "$work/thin1" >"$work/thin1.txt" 2>&1 || { cat "$work/thin1.txt"; fail "the thin gas on one rank exited $?"; }
on 3 "$vb" run "$work/gas.yaml" -o "$work/thin3" >"$work/thin3.txt" 2>&1; code=$?
[ "$code" = 0 ] || { cat "$work/thin3.txt"; fail "the thin gas over 3 ranks exited $code"; }
grep -qF "the gas is split over 2 of the 3 ranks" "$work/thin3.txt" || { cat "$work/thin3.txt"; fail "the log does not say that 2 of 3 ranks hold the gas"; }
"$vb" diff "$work/thin1/fields.h5" "$work/thin3/fields.h5" --rtol 1e-6 --atol 0 >"$work/diff.txt" ||
  { cat "$work/diff.txt"; fail "the thin gas over 3 ranks differs from one rank by more than rtol 1e-6"; }

# Bad input: the multigrid pressure solve runs on one process only.
"$vb" check "$m4" --set components.gas.solver.decomposition=z_slabs >"$work/bad.txt" 2>&1; code=$?
[ "$code" = 2 ] || { cat "$work/bad.txt"; fail "z_slabs with the multigrid pressure solve: exit $code, not 2"; }
grep -q "solver.decomposition" "$work/bad.txt" && grep -q "pressure_solver: pfmg" "$work/bad.txt" ||
  { cat "$work/bad.txt"; fail "the refusal of z_slabs with multigrid does not name the key and the fix"; }
# Slabs along x, as the DEM's: within rtol 1e-6 of the whole gas on 1, 2 and 3 ranks (mini
# Method 4's 10 cells along x: on 3 ranks slabs of 3 and 4 cells, narrower than a window).
xs=("${common[@]}" --set components.gas.solver.decomposition=x_slabs --set run.checkpoint.every=0.001)
for n in 1 2 3; do
  on "$n" "$vb" run "$m4" -o "$work/x$n" "${xs[@]}" >"$work/x$n.txt" 2>&1; code=$?
  [ "$code" = 0 ] || { cat "$work/x$n.txt"; fail "mini method 4 in x-slabs over $n ranks exited $code"; }
  agree whole "x$n" "x-slabs over $n ranks against the whole gas"
done
for n in 2 3; do
  [ "$(grep -cF "the gas is split over $n of the $n ranks in slabs along x" "$work/x$n.txt")" = 1 ] ||
    { cat "$work/x$n.txt"; fail "over $n ranks the log does not say once that the gas is split along x"; }
  ! "$vb" diff "$work/x1/fields.h5" "$work/x$n/fields.h5" --rtol 0 --atol 0 >/dev/null ||
    fail "x-slabs over $n ranks gave one rank's fields to the bit: was the gas split at all?"
done
rm -rf "$work/xre"; cp -r "$work/x2" "$work/xre"
ls "$work/xre/checkpoints" | tail -n +2 | while read -r c; do rm "$work/xre/checkpoints/$c"; done
on 3 "$vb" run --resume "$work/xre" >"$work/xre.txt" 2>&1 || { cat "$work/xre.txt"; fail "resuming the 2-rank x-slab run on 3 ranks exited $?"; }
agree whole xre "the 2-rank x-slab run resumed on 3 ranks against the whole gas"
# A periodic x cannot be cut into x-slabs (its images would lie across the box).
sed -e 's/decomposition: z_slabs/decomposition: x_slabs/' -e 's/inlet: inlet$/inlet: inlet\n    x_walls: periodic/' "$work/gas.yaml" >"$work/periodic.yaml"
"$vb" check "$work/periodic.yaml" >"$work/bad.txt" 2>&1; code=$?
[ "$code" = 2 ] || { cat "$work/periodic.yaml" "$work/bad.txt"; fail "x_slabs with a periodic x: exit $code, not 2"; }
grep -q "periodic.yaml.*solver.decomposition" "$work/bad.txt" && grep -qF "x_slabs cannot cut a periodic x axis" "$work/bad.txt" ||
  { cat "$work/bad.txt"; fail "the refusal of x_slabs with a periodic x does not name the file, the key and the fix"; }

# Boxes along x and z (solver.decomposition: boxes), as the DEM cuts its box on many ranks: 2 x 2
# boxes on 4 ranks (5 x 10 cells each) and 3 x 2 on 6 (3, 3 and 4 cells along x, narrower than
# a window) within rtol 1e-6 of the whole gas, split for real; a window without its corner cells
# (the cells diagonally beside a box) changes the fields by 7e-3 here, which this catches. The
# 4-rank run's first checkpoint resumed on 2 ranks (the shape chosen there: 1 x 2).
bx=("${common[@]}" --set components.gas.solver.decomposition=boxes --set run.checkpoint.every=0.001)
for g in 2,2 3,2; do
  n=$(( ${g%,*} * ${g#*,} ))
  on "$n" "$vb" run "$m4" -o "$work/b$n" "${bx[@]}" --set "components.gas.solver.rank_grid=[$g]" >"$work/b$n.txt" 2>&1; code=$?
  [ "$code" = 0 ] || { cat "$work/b$n.txt"; fail "mini method 4 in ${g/,/ x } boxes over $n ranks exited $code"; }
  [ "$(grep -cF "the gas is split over $n of the $n ranks in ${g/,/ x } boxes along x and z" "$work/b$n.txt")" = 1 ] ||
    { cat "$work/b$n.txt"; fail "over $n ranks the log does not say once that the gas is split in ${g/,/ x } boxes"; }
  agree whole "b$n" "${g/,/ x } boxes over $n ranks against the whole gas"
  ! "$vb" diff "$work/x1/fields.h5" "$work/b$n/fields.h5" --rtol 0 --atol 0 >/dev/null ||
    fail "${g/,/ x } boxes over $n ranks gave one rank's fields to the bit: was the gas split at all?"
done
rm -rf "$work/bre"; cp -r "$work/b4" "$work/bre"
ls "$work/bre/checkpoints" | tail -n +2 | while read -r c; do rm "$work/bre/checkpoints/$c"; done
on 2 "$vb" run --resume "$work/bre" --set components.gas.solver.rank_grid=[1,2] >"$work/bre.txt" 2>&1 ||
  { cat "$work/bre.txt"; fail "resuming the 4-rank boxes run on 2 ranks exited $?"; }
agree whole bre "the 4-rank boxes run resumed on 2 ranks against the whole gas"
# Bad input, by file and key: a rank_grid whose product is not the rank count; a rank_grid
# without boxes; boxes cutting a periodic x.
on 2 "$vb" run "$m4" -o "$work/bad22" "${bx[@]}" --set "components.gas.solver.rank_grid=[2,2]" >"$work/bad.txt" 2>&1; code=$?
[ "$code" = 2 ] || { cat "$work/bad.txt"; fail "a 2 x 2 rank_grid on 2 ranks: exit $code, not 2"; }
grep -q "method4.yaml" "$work/bad.txt" && grep -q "rank_grid=\[2,2\]):.*solver.rank_grid: 2 x 2 boxes" "$work/bad.txt" &&
  grep -qF "the product must be the rank count" "$work/bad.txt" ||
  { cat "$work/bad.txt"; fail "the refusal of a 2 x 2 rank_grid on 2 ranks does not name the file, the key and the rule"; }
"$vb" check "$m4" "${common[@]}" --set "components.gas.solver.rank_grid=[2,2]" >"$work/bad.txt" 2>&1; code=$?
[ "$code" = 2 ] && grep -qF "set solver.decomposition: boxes" "$work/bad.txt" ||
  { cat "$work/bad.txt"; fail "a rank_grid without boxes: exit $code, or the message does not say what to set"; }
sed -e 's/decomposition: z_slabs/decomposition: boxes, rank_grid: [2, 1]/' -e 's/inlet: inlet$/inlet: inlet\n    x_walls: periodic/' "$work/gas.yaml" >"$work/periodic_boxes.yaml"
"$vb" check "$work/periodic_boxes.yaml" >"$work/bad.txt" 2>&1; code=$?
[ "$code" = 2 ] && grep -q "periodic_boxes.yaml.*solver.rank_grid" "$work/bad.txt" && grep -qF "cannot cut a periodic x axis" "$work/bad.txt" ||
  { cat "$work/periodic_boxes.yaml" "$work/bad.txt"; fail "boxes cutting a periodic x: exit $code, or the message does not name the file, the key and the fix"; }

# The void fraction where the gas is split: every reader of the coupling's void fraction reads
# only its rank's window (the split gas, or a porous distributor feeding it), so the solid volume
# goes only to the ranks whose windows it reaches (a reverse halo exchange, rank_sums.hpp) and the
# gas makes it whole at the end of its step; the log says so once. Summing it onto the owned
# cells alone (no window layers) changes the fields by more than rtol 1e-6 on 3 ranks here, and so
# does summing the set-up's and the first step's deposits onto the windows (the gas starts from
# the whole bed). The z-slab runs above went that way; here the porous distributor's chain on 3
# ranks, and a probe reading the coupling's void fraction itself, which has it summed onto every
# rank as before (the log silent), both within rtol 1e-6 of one rank.
[ "$(grep -cF "the solid volume goes to the ranks whose gas windows it reaches" "$work/s3.txt")" = 1 ] ||
  { cat "$work/s3.txt"; fail "the split gas's run does not say once that the solid volume goes to the windows"; }
grep -qE "gas/vans .* [0-9]+ of [0-9]+ steps ended with the fields whole, the others on the ranks' windows and read boxes" "$work/s3.txt" ||
  { cat "$work/s3.txt"; fail "the split gas's steps did not end on the windows and read boxes"; }
m3p="$src/pipelines/mini/method3_porous.yaml"
"$vb" run "$m3p" -o "$work/p1" "${common[@]}" >"$work/p1.txt" 2>&1 || { cat "$work/p1.txt"; fail "mini method 3 porous on one rank exited $?"; }
on 3 "$vb" run "$m3p" -o "$work/p3" "${slabs[@]}" >"$work/p3.txt" 2>&1 || { cat "$work/p3.txt"; fail "mini method 3 porous in z-slabs over 3 ranks exited $?"; }
grep -qF "the solid volume goes to the ranks whose gas windows it reaches" "$work/p3.txt" ||
  { cat "$work/p3.txt"; fail "through the porous distributor the solid volume does not go to the windows"; }
agree p1 p3 "mini method 3 porous in z-slabs over 3 ranks against the whole gas on one"
direct=(--set 'components.fields.fields=[void_fraction, gas.pressure]')
"$vb" run "$m4" -o "$work/d1" "${common[@]}" "${direct[@]}" >"$work/d1.txt" 2>&1 || { cat "$work/d1.txt"; fail "mini method 4 with the void fraction probed on one rank exited $?"; }
on 3 "$vb" run "$m4" -o "$work/d3" "${slabs[@]}" "${direct[@]}" >"$work/d3.txt" 2>&1 || { cat "$work/d3.txt"; fail "mini method 4 with the void fraction probed over 3 ranks exited $?"; }
! grep -qF "the solid volume goes to the ranks whose gas windows" "$work/d3.txt" ||
  fail "with a probe reading the coupling's void fraction, the solid volume went to the windows only"
agree d1 d3 "the coupling's void fraction probed over 3 ranks against one rank"

# The momentum systems by hypre's Struct BiCGSTAB with diagonal scaling (solver.momentum_solver:
# hypre_bicgstab), the same method as ours in hypre's implementation: z-slabs on 3 ranks and 2 x 2
# boxes on 4 within rtol 1e-6 of the whole gas (ours, one rank); a gas periodic in x and y on 3
# ranks within rtol 1e-6 of one rank (atol 1e-12: a velocity that is zero but for round-off).
hy=(--set components.gas.solver.momentum_solver=hypre_bicgstab)
on 3 "$vb" run "$m4" -o "$work/h3" "${slabs[@]}" "${hy[@]}" >"$work/h3.txt" 2>&1 || { cat "$work/h3.txt"; fail "hypre's momentum solve in z-slabs over 3 ranks exited $?"; }
agree whole h3 "hypre's momentum solve in z-slabs over 3 ranks against the whole gas"
on 4 "$vb" run "$m4" -o "$work/h4" "${bx[@]}" "${hy[@]}" --set "components.gas.solver.rank_grid=[2,2]" >"$work/h4.txt" 2>&1 ||
  { cat "$work/h4.txt"; fail "hypre's momentum solve in 2 x 2 boxes over 4 ranks exited $?"; }
agree whole h4 "hypre's momentum solve in 2 x 2 boxes over 4 ranks against the whole gas"
sed -e 's/inlet: inlet$/inlet: inlet\n    x_walls: periodic\n    y_walls: periodic/' "$work/gas.yaml" >"$work/periodic_gas.yaml"
"$vb" run "$work/periodic_gas.yaml" -o "$work/pg1" >"$work/pg1.txt" 2>&1 || { cat "$work/pg1.txt"; fail "the periodic gas on one rank exited $?"; }
on 3 "$vb" run "$work/periodic_gas.yaml" -o "$work/pg3" "${hy[@]}" >"$work/pg3.txt" 2>&1 || { cat "$work/pg3.txt"; fail "the periodic gas over 3 ranks with hypre's momentum solve exited $?"; }
"$vb" diff "$work/pg1/fields.h5" "$work/pg3/fields.h5" --rtol 1e-6 --atol 1e-12 >"$work/diff.txt" ||
  { cat "$work/diff.txt"; fail "the periodic gas with hypre's momentum solve over 3 ranks differs from one rank"; }

# The paper's rank count: a gas alone of 20 x 2 x 24 cells on 24 ranks takes 4 x 6 boxes (as the
# paper's 100 x 80 cells would), within rtol 1e-6 of one rank (atol 1e-12: velocities that are
# zero but for round-off).
sed -e 's/hi: \[0.02, 0.004, 0.004\], cells: \[10, 2, 2\]/hi: [0.04, 0.004, 0.048], cells: [20, 2, 24]/' \
    -e 's/decomposition: z_slabs/decomposition: boxes/' "$work/gas.yaml" >"$work/g24.yaml"
"$vb" run "$work/g24.yaml" -o "$work/g24_1" >"$work/g24_1.txt" 2>&1 || { cat "$work/g24.yaml" "$work/g24_1.txt"; fail "the 20 x 24 gas on one rank exited $?"; }
on 24 "$vb" run "$work/g24.yaml" -o "$work/g24" >"$work/g24.txt" 2>&1 || { cat "$work/g24.txt"; fail "the 20 x 24 gas over 24 ranks exited $?"; }
grep -qF "the gas is split over 24 of the 24 ranks in 4 x 6 boxes along x and z" "$work/g24.txt" ||
  { cat "$work/g24.txt"; fail "24 ranks did not take 4 x 6 boxes"; }
"$vb" diff "$work/g24_1/fields.h5" "$work/g24/fields.h5" --rtol 1e-6 --atol 1e-12 >"$work/diff.txt" ||
  { cat "$work/diff.txt"; fail "the gas in 4 x 6 boxes over 24 ranks differs from one rank"; }

echo "cli mpi_gas_slabs: the gas in z-slabs on 1, 2 and 3 ranks agrees within rtol 1e-6 (20 gas steps of mini Method 4), and with the whole gas on one rank; a 2-rank checkpoint resumed on 3; more ranks than layers; x-slabs on 1, 2 and 3 ranks within rtol 1e-6 of the whole gas and resumed on 3; multigrid with z_slabs and x_slabs with a periodic x refused; 2 x 2 boxes on 4 ranks and 3 x 2 on 6 within rtol 1e-6 of the whole gas and resumed on 2; bad rank grids refused; the solid volume onto the windows (porous chain included) or, with a probe on the coupling's void fraction, onto every rank; hypre's momentum solve in z-slabs, boxes and a periodic gas; 4 x 6 boxes on 24 ranks"
