#!/usr/bin/env bash
# The DEM of the full Wurster's checkpoint (45,000 particles at 5.5 s,
# runs/wurster45k; gas off: the fluidized bed falls and slumps against the
# chamber, plate and tube) on this machine's two cores, five ways in each
# round: granflow's engine (Dem::run) on 1 and 2 threads
# (benches/dem_state_timing.rs), granflow-parallel on 1 rank of 1 and of 2
# threads and on 2 ranks of 1 thread (the root crate's
# `granflow-ranks-state`, feature `mpi`). STEPS steps timed after 100;
# ROUNDS rounds interleaved, every round printed, then one markdown table.
#
#   bash benches/ranks_apparatus.sh [STEPS] [ROUNDS]   (defaults 2000 3)
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-2000}
rounds=${2:-3}
bash scripts/install_mpi.sh
cargo build --release -q --features mpi --bin granflow-ranks-state
engine=$(bash benches/bench_bin.sh dem_state_timing)
ranks=target/release/granflow-ranks-state
ckpt=target/ckpt/wurster45k.ckpt
mkdir -p target/ckpt
[ -s "$ckpt" ] || gunzip -c runs/wurster45k/checkpoint.ckpt.gz > "$ckpt"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
n=45000
rows=()
for r in $(seq 1 "$rounds"); do
  e1=$(RAYON_NUM_THREADS=1 "$engine" - "$ckpt" "$steps" 1 100 | awk '{print $1}')
  e2=$(RAYON_NUM_THREADS=2 "$engine" - "$ckpt" "$steps" 1 100 | awk '{print $1}')
  line=()
  for cfg in "1 1" "1 2" "2 1"; do
    set -- $cfg
    out=$(RAYON_NUM_THREADS=$2 mpirun --oversubscribe --bind-to none -np "$1" "$ranks" "$ckpt" --steps "$steps")
    echo "round $r: $1 rank(s) x $2 thread(s): $out"
    line+=("$(echo "$out" | head -n 1 | awk '{for (i=1;i<=NF;i++) if ($i=="particle_steps_per_s") print $(i+1)}')")
  done
  rate() { python3 -c "print(f'{$n / ($1 * 1e-3):.4e}')"; }
  echo "round $r: engine 1 thread $e1 ms/step, 2 threads $e2 ms/step"
  rows+=("| $r | $(rate "$e1") | $(rate "$e2") | ${line[0]} | ${line[1]} | ${line[2]} | $(python3 -c "print(f'{${line[2]}/${line[1]}:.2f}')") | $(python3 -c "print(f'{${line[2]}/${line[0]}:.2f}')") |")
done
echo
echo "| round | engine, 1 thread | engine, 2 threads | 1 rank x 1 thread | 1 rank x 2 threads | 2 ranks x 1 thread | 2 ranks / 1 rank x 2 threads | 2 ranks / 1 rank x 1 thread |"
echo "|---:|---:|---:|---:|---:|---:|---:|---:|"
printf '%s\n' "${rows[@]}"
