#!/usr/bin/env bash
# granflow vs LIGGGHTS 3.8 on the same dense bed, on 1 and 2 cores, in one run.
# Not part of CI. Needs `apt-get install liggghts` (LIGGGHTS-PUBLIC 3.8, with
# mpirun). The bed: 23 x 23 x 19 = 10,051 of the paper's particles (d 3 mm,
# 1500 kg/m3, E 2.5e8 Pa, nu 0.25, e 0.8, mu 0.1) on a simple-cubic lattice of
# spacing 3 mm (every neighbour touching, no initial overlap) on a plate; Hertz with tangential
# history, dt 2e-6 s, skin 0.3 mm, gravity. Prints particle-steps per second
# per core of both and the ratio granflow / LIGGGHTS. LIGGGHTS on two cores
# runs on the grid `processors * * 1` (the bed lies on the plate: its own
# choice cuts z and leaves a rank without atoms), its atoms per rank
# printed.
#
#   bash benches/peers/liggghts_bed.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/../.."
steps=${1:-2000}
command -v liggghts >/dev/null || { echo "liggghts not installed (apt-get install liggghts)"; exit 1; }
gf_bin=$(bash benches/bench_bin.sh dem_bed_timing)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/in.bed" <<IN
atom_style granular
atom_modify map array sort 1000 0.0
boundary f f f
processors * * 1
newton off
communicate single vel yes
units si
region domain block -0.01 0.08 -0.01 0.08 -0.01 0.25 units box
create_box 1 domain
neighbor 0.0003 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 2.5e8
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.8
fix m4 all property/global coefficientFriction peratomtypepair 1 0.1
pair_style gran model hertz tangential history
pair_coeff * *
timestep 2e-6
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix zwall all wall/gran model hertz tangential history primitive type 1 zplane 0.0
lattice sc 0.003 origin 0.5 0.5 0.5
region bed block 0 0.069 0 0.069 0 0.057 units box
create_atoms 1 region bed
set group all density 1500 diameter 0.003
fix integr all nve/sphere
thermo 1000
run 100
run ${steps}
IN
rate_l() { # procs -> particle-steps/s
  (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$1" liggghts -in in.bed -log none -echo none -screen "screen.$1" >/dev/null 2>&1)
  # The last run's loop time and its atoms per rank (max/min of the Nlocal
  # line: on two ranks, the two ranks' counts).
  awk -v s="$steps" '/^Loop time of/ {t=$4; n=$12} /^Nlocal:/ {mx=$4; mn=$6} END {printf "%.4e %d %s %d/%d\n", n*s/t, n, t, mx, mn}' "$work/screen.$1"
}
for p in 1 2; do
  read -r lig natoms lt per_rank < <(rate_l "$p")
  gf_line=$(RAYON_NUM_THREADS=$p "$gf_bin" "$steps")
  gf=$(echo "$gf_line" | awk '{for (i=1;i<=NF;i++) if ($i=="particle_steps_per_s") print $(i+1)}')
  echo "cores $p: LIGGGHTS $natoms atoms, atoms per rank max/min $per_rank, ${lt}s -> $lig particle-steps/s ($(python3 -c "print(f'{$lig/$p:.3e}')") per core)"
  echo "cores $p: $gf_line"
  echo "cores $p: ratio granflow / LIGGGHTS = $(python3 -c "print(f'{$gf/$lig:.2f}')")"
done
