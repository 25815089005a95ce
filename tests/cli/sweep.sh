#!/usr/bin/env bash
# vibrobed sweep on the mini scene in seconds: pipelines/mini/sweep.yaml (2 methods x 2 amplitudes)
# cut to a few gas steps, two runs at a time; the table, CSV, HDF5 and SVG hold every run; an
# existing sweep is not overwritten; --emit-jobs writes one script per run; a bad sweep file gives
# file:line:col.
set -u
vb="$1"; src="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
short=(--set run.end_time=0.002 --set components.frames.every=0.0005 --set components.fields.every=0.001
       --set run.checkpoint.every=-1 --t-start 0 --t-end 0.002 --lag 0.001 --segments 1)
runs="method3_A3.0mm method3_A4.5mm method4_A3.0mm method4_A4.5mm"

"$vb" sweep "$src/pipelines/mini/sweep.yaml" -o "$work/s" -j 2 "${short[@]}" >"$work/out.txt" 2>&1 \
  || { cat "$work/out.txt"; fail "sweep"; }
for f in summary.txt sweep.csv sweep.h5 fig8_cc.svg fig9_bubbles.svg fig8_cc.png fig9_bubbles.png; do [ -s "$work/s/$f" ] || fail "no $f"; done
for r in $runs; do
  grep -qE "^$r +method[34] +[34]\.[05]0 +[0-9.]+ .* ok$" "$work/s/summary.txt" || fail "summary row of $r: $(cat "$work/s/summary.txt")"
  grep -qE "^$r,method[34],0\.00(3|45),\"ok\",[0-9]" "$work/s/sweep.csv" || fail "CSV row of $r: $(cat "$work/s/sweep.csv")"
  [ -s "$work/s/runs/$r/probes.h5" ] && [ -s "$work/s/runs/$r/analysis/summary.txt" ] || fail "results of $r"
  # The run got the amplitude of its row.
  case "$r" in *_A3.0mm) a=0.003 ;; *) a=0.0045 ;; esac
  awk -v a="$a" '$1 == "amplitude:" && $2 + 0 == a + 0 { found = 1 } END { exit !found }' "$work/s/runs/$r/pipeline.yaml" \
    || fail "amplitude of $r: $(grep amplitude "$work/s/runs/$r/pipeline.yaml")"
done
grep -q "started method4_A4.5mm (4/4)" "$work/out.txt" || fail "progress lines: $(cat "$work/out.txt")"
for m in method3 method4; do
  grep -q "data-name=\"$m\"" "$work/s/fig8_cc.svg" || fail "no $m line in fig8"
  [ "$(grep -c "data-name=\"$m\"" "$work/s/fig9_bubbles.svg")" = 2 ] || fail "fig9: $m not in both panels"
done

# An existing sweep is not overwritten (exit 2, nothing run); --gather-only tabulates it again.
"$vb" sweep "$src/pipelines/mini/sweep.yaml" -o "$work/s" "${short[@]}" >"$work/out2.txt" 2>&1; rc=$?
[ $rc = 2 ] || fail "second sweep without --overwrite should exit 2, got $rc: $(cat "$work/out2.txt")"
grep -q "4 results directories exist already" "$work/out2.txt" || fail "refusal message: $(cat "$work/out2.txt")"
"$vb" sweep "$src/pipelines/mini/sweep.yaml" -o "$work/s" --gather-only "${short[@]}" >"$work/out3.txt" 2>&1 \
  || fail "gather-only: $(cat "$work/out3.txt")"
grep -q "(4 runs, 4 analysed)" "$work/out3.txt" || fail "gather-only table: $(cat "$work/out3.txt")"

# Cluster jobs: one script per run and a note on gathering; nothing runs.
"$vb" sweep "$src/pipelines/mini/sweep.yaml" -o "$work/j" --emit-jobs "$work/jobs" >"$work/out4.txt" 2>&1 || fail "emit-jobs"
[ "$(ls "$work/jobs"/method*.sh | wc -l)" = 4 ] || fail "job scripts: $(ls "$work/jobs")"
grep -q -- "--gather-only" "$work/jobs/GATHER.txt" || fail "gather note"
bash -n "$work/jobs/method4_A4.5mm.sh" || fail "job script is not valid bash"
grep -q "components.shaker.amplitude=0.0045" "$work/jobs/method4_A4.5mm.sh" || fail "job script amplitude"
[ ! -e "$work/j" ] || fail "emit-jobs must not run anything"
grep -q -- "run --resume" "$work/jobs/method4_A4.5mm.sh" || fail "a resubmitted job must resume from its checkpoint"
# Multi-rank jobs (issue 13): one run over the job's ranks, started by the launcher, threads per rank.
"$vb" sweep "$src/pipelines/mini/sweep.yaml" -o "$work/j" --emit-jobs "$work/jobs24" --ranks 24 --threads 2 >"$work/out4b.txt" 2>&1 || fail "emit-jobs --ranks"
j="$work/jobs24/method4_A4.5mm.sh"
bash -n "$j" || fail "multi-rank job script is not valid bash"
grep -q "^#SBATCH --ntasks=24$" "$j" || fail "multi-rank job: no --ntasks=24: $(cat "$j")"
grep -q "^#SBATCH --cpus-per-task=2$" "$j" || fail "multi-rank job: no --cpus-per-task=2"
grep -q "^export OMP_NUM_THREADS=2$" "$j" || fail "multi-rank job: OMP_NUM_THREADS not set"
[ "$(grep -c "exec srun -n 24 " "$j")" = 2 ] || fail "multi-rank job: the run and its resume must both go through srun -n 24: $(cat "$j")"
grep -q "^#SBATCH --ntasks=1$" "$work/jobs/method4_A4.5mm.sh" || fail "a one-rank job keeps --ntasks=1"
! grep -q "srun" "$work/jobs/method4_A4.5mm.sh" || fail "a one-rank job needs no launcher"

# A bad sweep file: file:line:col: key.
printf 'output_dir: x\nmethods:\n  - {name: m, pipeline: method4.yaml, amplitudes: [0.001], sets: []}\n' >"$work/bad.yaml"
"$vb" sweep "$work/bad.yaml" >"$work/out5.txt" 2>&1; rc=$?
[ $rc = 2 ] || fail "bad sweep file should exit 2, got $rc"
grep -q "bad.yaml:3:[0-9]*: methods\[0\].sets: unknown key 'sets'; did you mean 'set'?" "$work/out5.txt" \
  || fail "bad sweep message: $(cat "$work/out5.txt")"
echo "cli sweep: all checks passed"
