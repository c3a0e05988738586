#!/usr/bin/env bash
# Two builds of the DEM engine against each other on the 10,000-particle
# poured peer bed, on a shared machine whose speed drifts by 15-40 %
# between minutes: both builds run at once, one per core (one thread
# each), and swap cores every round, so that each round's ratio sees the
# same moment. Prints each round and the mean ratios B/A of the total and
# of the pair pass, with each build's state hash (equal hashes: the two
# builds give the same bits).
#
#   bash benches/bench_bin.sh dem_poured_bed_timing   # prints BIN
#   cp BIN /tmp/engine_a
#   (change the engine, build again)
#   bash benches/engine_ab.sh /tmp/engine_a "$(bash benches/bench_bin.sh dem_poured_bed_timing)" [MODE] [ROUNDS] [STEPS]
#
# MODE: liggghts (the peer script's contact configuration, the default)
# or default (granflow's damping quadrature). Needs two cores and taskset.
set -euo pipefail
cd "$(dirname "$0")/.."
a=${1:?build A}
b=${2:?build B}
mode=${3:-liggghts}
rounds=${4:-6}
steps=${5:-1000}
beds=target/peer-beds
bed=$beds/bed_10000_0.1.txt
mkdir -p "$beds"
[ -s "$bed" ] || gunzip -c benches/peers/beds/bed_10000_0.1.txt.gz > "$bed"
arg=$([ "$mode" = default ] && echo default || echo liggghts-like)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
field() { grep -oE "$2 [0-9a-f.e+]+" "$1" | head -1 | cut -d' ' -f2; }
pairs() { grep -oE 'pairs [0-9.]+ walls' "$1" | cut -d' ' -f2; }
for r in $(seq "$rounds"); do
  if [ $((r % 2)) = 1 ]; then ca=0; cb=1; else ca=1; cb=0; fi
  RAYON_NUM_THREADS=1 taskset -c $ca "$a" "$bed" 0.1 "$steps" "$arg" > "$work/a" 2>&1 &
  RAYON_NUM_THREADS=1 taskset -c $cb "$b" "$bed" 0.1 "$steps" "$arg" > "$work/b" 2>&1 &
  wait
  echo "$(field "$work/a" seconds) $(field "$work/b" seconds) $(pairs "$work/a") $(pairs "$work/b") $(field "$work/a" state_fnv) $(field "$work/b" state_fnv)"
done | awk '{
  printf "round %d: A %.3f s, B %.3f s (B/A %.3f); pair pass A %.3f, B %.3f ms per step (B/A %.3f); states %s %s\n", NR, $1, $2, $2 / $1, $3, $4, $4 / $3, $5, $6
  ta += $1; tb += $2; pa += $3; pb += $4
} END { printf "mean B/A: total %.3f, pair pass %.3f (%d rounds)\n", tb / ta, pb / pa, NR }'
