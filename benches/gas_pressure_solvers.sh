#!/usr/bin/env bash
# The pressure-solver comparison of the gas chapter: whole gas steps on
# isotropic granulator columns of 24k-152k cells (0.2 x 0.2 x 0.6 m, packed
# bed in the lower third, air at 75 C at 1.5 m/s, dt 2e-4 s or CFL 0.5,
# warm-started CG to 1e-8), multigrid- against Jacobi-preconditioned CG, on
# 1 and 2 threads. Prints one line per run. Not part of CI.
#
#   bash benches/gas_pressure_solvers.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-30}
gas_bin=$(bash benches/bench_bin.sh gas_bed_timing granflow-gas)
for n in 20 25 30 35 37; do
  for pre in multigrid jacobi; do
    for t in 1 2; do
      printf "%-9s " "$pre"
      RAYON_NUM_THREADS=$t "$gas_bin" "$n" "$n" $((3 * n)) "$steps" "$pre"
    done
  done
done
