#!/usr/bin/env bash
# The coupling of two builds alternately, twice (these machines are noisy: compare ratios within
# one run), for trilinear and square-filter interpolation, random and cell-sorted particle order,
# one and two threads; one line per case with bench_gas_step's deposit, force and total wall ns
# per particle per gas step. About 3 minutes on 2 quiet cores.
#   bash tests/bench/compare_coupling.sh OLD_BUILD/tests NEW_BUILD/tests
set -u
old="$1"; new="$2"
for round in 1 2; do
  for b in "$old" "$new"; do
    for interp in trilinear square_filter; do
      for order in random cell_sorted; do
        COUPLING_ORDER=$order COUPLING_INTERPOLATION=$interp GAS_SOLVERS=pfmg "$b/bench_gas_step" 200000 10 |
          while read -r line; do
            keys=$(echo "$line" | tr ' ' '\n' | grep -E '^(threads|deposit_ns_per_particle|force_ns_per_particle|coupling_ns_per_particle)=' | tr '\n' ' ')
            echo "round=$round build=$b interpolation=$interp order=$order $keys"
          done
      done
    done
  done
done
