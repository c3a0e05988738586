#!/usr/bin/env bash
# granflow vs LIGGGHTS 3.8 on the same poured and settled random bed, on 1
# and 2 cores, in one run. Not part of CI; needs `apt-get install liggghts`.
#
# The bed: N of the paper's particles (d 3 mm, 1500 kg/m3, E 2.5e8 Pa,
# nu 0.25, e 0.8, mu 0.1) poured by LIGGGHTS (insert/pack) into an L x L box
# of six plane walls of the particles' material and settled under gravity
# until the RMS speed is below 1 mm/s; the positions are written as text
# once (kept, gzip-compressed, in benches/peers/beds/ and unpacked into target/peer-beds/) and loaded into granflow
# (examples/dem_poured_bed_timing.rs). Both then time STEPS steps of Hertz
# with tangential history, dt 2e-6 s, skin 0.6 mm, gravity.
# Prints particle-steps per second of both and the ratio granflow / LIGGGHTS,
# then a bound: granflow on the same bed without friction, which no change
# to the tangential law's arithmetic can beat.
#
#   bash benches/peers/liggghts_poured_bed.sh [N] [L] [STEPS]
#   (defaults: 10000 0.1 5000; the issue's second bed: 45000 0.2)
set -euo pipefail
cd "$(dirname "$0")/../.."
n=${1:-10000}
side=${2:-0.1}
steps=${3:-5000}
command -v liggghts >/dev/null || { echo "liggghts not installed (apt-get install liggghts)"; exit 1; }
cargo build --release --example dem_poured_bed_timing -q
beds=target/peer-beds
mkdir -p "$beds"
bed="$beds/bed_${n}_${side}.txt"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
height=0.12
common() {
cat <<IN
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block 0 ${side} 0 ${side} 0 ${height} units box
create_box 1 domain
neighbor 0.0006 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 2.5e8
fix m2 all property/global poissonsRatio peratomtype 0.25
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.8
fix m4 all property/global coefficientFriction peratomtypepair 1 0.1
pair_style gran model hertz tangential history
pair_coeff * *
timestep 2e-6
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix w1 all wall/gran model hertz tangential history primitive type 1 xplane 0.0
fix w2 all wall/gran model hertz tangential history primitive type 1 xplane ${side}
fix w3 all wall/gran model hertz tangential history primitive type 1 yplane 0.0
fix w4 all wall/gran model hertz tangential history primitive type 1 yplane ${side}
fix w5 all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix w6 all wall/gran model hertz tangential history primitive type 1 zplane ${height}
IN
}
# A bed poured once is kept in the repository (benches/peers/beds/), so
# that a new machine times the same bed without pouring it again.
kept=benches/peers/beds/bed_${n}_${side}.txt.gz
if [ ! -s "$bed" ] && [ -s "$kept" ]; then
  gunzip -c "$kept" > "$bed"
fi
if [ ! -s "$bed" ]; then
  # RMS speed 1 mm/s: kinetic energy 0.5 N m (1e-3)^2.
  ke=$(python3 -c "print(0.5 * $n * 2.1206e-5 * 1e-6)")
  { common; cat <<IN
fix pts all particletemplate/sphere 15485863 atom_type 1 density constant 1500 radius constant 0.0015
fix pdd all particledistribution/discrete 32452843 1 pts 1.0
region ins block 0.0016 $(python3 -c "print($side - 0.0016)") 0.0016 $(python3 -c "print($side - 0.0016)") 0.0016 $(python3 -c "print($height - 0.0016)") units box
fix ins all insert/pack seed 49979693 distributiontemplate pdd insert_every once overlapcheck yes all_in yes particles_in_region ${n} region ins
fix integr all nve/sphere
variable k equal ke
thermo_style custom step atoms ke
thermo 5000
run 1
unfix ins
label loop
run 10000
if "\${k} < ${ke}" then "jump SELF done"
jump SELF loop
label done
dump d all custom 1 bed.dump x y z radius
run 1
IN
  } > "$work/in.pour"
  (cd "$work" && liggghts -in in.pour -log pour.log -echo none -screen pour.screen >/dev/null 2>&1)  # -screen none crashes LIGGGHTS 3.8
  # The first frame's N rows (awk stops by itself: `| head` would end the
  # script by SIGPIPE under pipefail, the dump holding two frames).
  awk -v n="$n" 'f && c < n {print $1, $2, $3, $4; c++} /ITEM: ATOMS/ {f = 1}' "$work/bed.dump" > "$bed"
  mkdir -p "$(dirname "$kept")"
  gzip -9 -c "$bed" > "$kept"
  echo "poured and settled $(wc -l < "$bed") particles into $bed (kept as $kept: commit it)"
fi
# Timing input: read the bed back as atoms.
python3 - "$bed" "$work/bed.data" "$side" "$height" <<'PY'
import sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
side, height = float(sys.argv[3]), float(sys.argv[4])
with open(sys.argv[2], "w") as f:
    f.write("LIGGGHTS data file: poured bed\n\n%d atoms\n1 atom types\n\n" % len(rows))
    f.write("0 %g xlo xhi\n0 %g ylo yhi\n0 %g zlo zhi\n\nAtoms\n\n" % (side, side, height))
    for i, r in enumerate(rows):
        d = 2 * float(r[3])
        f.write("%d 1 %g 1500 %s %s %s\n" % (i + 1, d, r[0], r[1], r[2]))
PY
{ common | sed 's/^create_box 1 domain$//; s/^region domain.*$//'; cat <<IN
fix integr all nve/sphere
thermo 1000
run 100
run ${steps}
IN
} | sed "s|^units si|units si\nread_data bed.data|" | grep -v "^$" > "$work/in.time"
rate_l() { # procs -> particle-steps/s
  (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$1" liggghts -in in.time -log none -echo none -screen "screen.$1" >/dev/null 2>&1)
  awk -v s="$steps" '/^Loop time of/ {t=$4; n=$12} END {printf "%.4e %d %s\n", n*s/t, n, t}' "$work/screen.$1"
}
rate_g() { # granflow's line -> its particle-steps/s
  echo "$1" | awk '{for (i=1;i<=NF;i++) if ($i=="particle_steps_per_s") print $(i+1)}'
}
for p in 1 2; do
  read -r lig natoms lt < <(rate_l "$p")
  gf_line=$(RAYON_NUM_THREADS=$p target/release/examples/dem_poured_bed_timing "$bed" "$side" "$steps")
  gf=$(rate_g "$gf_line")
  echo "cores $p: LIGGGHTS $natoms atoms ${lt}s -> $lig particle-steps/s ($(python3 -c "print(f'{$lig/$p:.3e}')") per core)"
  echo "cores $p: $gf_line"
  echo "cores $p: ratio granflow / LIGGGHTS = $(python3 -c "print(f'{$gf/$lig:.2f}')")"
  # The bound: the same bed without friction (no tangential spring, history
  # or torque), over its first 1,000 steps (without friction the bed slumps
  # and loses contacts: about 9 % of them by then). Its ratio is the most
  # any change to the tangential law could give (against LIGGGHTS's full
  # model).
  bsteps=$(( steps < 1000 ? steps : 1000 ))
  b_line=$(RAYON_NUM_THREADS=$p target/release/examples/dem_poured_bed_timing "$bed" "$side" "$bsteps" frictionless)
  b=$(rate_g "$b_line")
  echo "cores $p: bound, $b_line"
  echo "cores $p: bound ratio granflow (no friction) / LIGGGHTS = $(python3 -c "print(f'{$b/$lig:.2f}')")"
done
