#!/usr/bin/env bash
# granflow vs LIGGGHTS 3.8 on the same poured and settled random bed, on 1
# and 2 cores, in one run. Not part of CI; needs `apt-get install liggghts`.
#
# The bed: N of the paper's particles (d 3 mm, 1500 kg/m3, E 2.5e8 Pa,
# nu 0.25, e 0.8, mu 0.1) poured by LIGGGHTS (insert/pack) into an L x L box
# of six plane walls of the particles' material and settled under gravity
# until the RMS speed is below 1 mm/s; the positions are written as text
# once (kept, gzip-compressed, in benches/peers/beds/ and unpacked into target/peer-beds/) and loaded into granflow
# (benches/dem_poured_bed_timing.rs). Both start from these positions at
# rest with no contact history (a LIGGGHTS restart's histories cannot be
# written out for granflow), both sort their atoms in memory by cell
# (granflow at its first list build, LIGGGHTS by `atom_modify sort` at each
# run's setup and every 1,000 steps), and both then time STEPS steps of
# Hertz with tangential history, dt 2e-6 s, skin 0.6 mm, gravity, after
# 100 steps not timed. LIGGGHTS on two cores is two MPI ranks on the grid
# `processors * * 1`: the bed lies on the floor, so the box is cut in x and
# y where the particles are (LIGGGHTS's own choice cuts the longest side,
# z, and leaves the upper rank with no atoms); its atoms per rank are
# printed so that an idle rank shows. granflow on two cores is two rayon
# threads, and also two MPI ranks of one thread each (granflow-parallel's
# `granflow-ranks-bed`, its slabs balanced by particles; its particles and
# ghosts per rank printed); on one core, one rank.
# Prints, for ROUNDS rounds interleaved: particle-steps per second of both,
# the ratio granflow / LIGGGHTS, and a bound: granflow on the same bed
# without friction, which no change to the tangential law's arithmetic can
# beat; then the rounds as one markdown table.
#
#   bash benches/peers/liggghts_poured_bed.sh [N] [L] [STEPS] [ROUNDS]
#   (defaults: 10000 0.1 5000 3; the second bed: 45000 0.2)
set -euo pipefail
cd "$(dirname "$0")/../.."
n=${1:-10000}
side=${2:-0.1}
steps=${3:-5000}
rounds=${4:-3}
command -v liggghts >/dev/null || { echo "liggghts not installed (apt-get install liggghts)"; exit 1; }
gf_bin=$(bash benches/bench_bin.sh dem_poured_bed_timing)
bash scripts/install_mpi.sh
cargo build --release -q -p granflow-parallel --features mpi --bin granflow-ranks-bed
gr_bin=target/release/granflow-ranks-bed
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
beds=target/peer-beds
mkdir -p "$beds"
bed="$beds/bed_${n}_${side}.txt"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
height=0.12
common() {
cat <<IN
atom_style granular
atom_modify map array sort 1000 0.0
boundary f f f
processors * * 1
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
rate_l() { # procs -> particle-steps/s, atoms, seconds, atoms per rank (max/min)
  (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$1" liggghts -in in.time -log none -echo none -screen "screen.$1" >/dev/null 2>&1)
  # The last run's loop time and its Nlocal line ("Nlocal: AVE ave MAX max
  # MIN min"): on two ranks max and min are the two ranks' atoms, so an idle
  # rank shows as min 0.
  awk -v s="$steps" '/^Loop time of/ {t=$4; n=$12} /^Nlocal:/ {mx=$4; mn=$6} END {printf "%.4e %d %s %d/%d\n", n*s/t, n, t, mx, mn}' "$work/screen.$1"
}
rate_g() { # granflow's line -> its particle-steps/s
  echo "$1" | awk '{for (i=1;i<=NF;i++) if ($i=="particle_steps_per_s") print $(i+1)}'
}
ratio() { python3 -c "print(f'{$1/$2:.2f}')"; }
# Rounds interleaved (LIGGGHTS, granflow, the bound; one core, then two),
# each round printed: on a shared machine a round's three numbers were
# taken within a minute of each other, and only ratios within a round
# compare.
summary=()
for r in $(seq 1 "$rounds"); do
  for p in 1 2; do
    read -r lig natoms lt per_rank < <(rate_l "$p")
    gf_line=$(RAYON_NUM_THREADS=$p "$gf_bin" "$bed" "$side" "$steps")
    gf=$(rate_g "$gf_line")
    gr_out=$(RAYON_NUM_THREADS=1 mpirun --oversubscribe --bind-to none -np "$p" "$gr_bin" --bed "$bed" --side "$side" --steps "$steps")
    gr=$(rate_g "$(echo "$gr_out" | head -n 1)")
    gr_ranks=$(echo "$gr_out" | awk '/^rank / {printf "%s%s", s, $4; s="/"}')
    echo "round $r cores $p: granflow on $p ranks: $gr_out"
    echo "round $r cores $p: LIGGGHTS $natoms atoms, atoms per rank max/min $per_rank, ${lt}s -> $lig particle-steps/s ($(python3 -c "print(f'{$lig/$p:.3e}')") per core)"
    echo "round $r cores $p: $gf_line"
    # The bound: the same bed without friction (no tangential spring,
    # history or torque), over its first 1,000 steps (without friction the
    # bed slumps and loses contacts: about 9 % of them by then). Its ratio
    # is the most any change to the tangential law could give (against
    # LIGGGHTS's full model).
    bsteps=$(( steps < 1000 ? steps : 1000 ))
    b_line=$(RAYON_NUM_THREADS=$p "$gf_bin" "$bed" "$side" "$bsteps" frictionless)
    b=$(rate_g "$b_line")
    echo "round $r cores $p: bound, $b_line"
    line="| $n | $r | $p | $per_rank | $lig | $gf | $(ratio "$gf" "$lig") | $(ratio "$b" "$lig") | $gr_ranks | $gr | $(ratio "$gr" "$lig") |"
    echo "round $r cores $p: ratio granflow / LIGGGHTS = $(ratio "$gf" "$lig"), bound (no friction) / LIGGGHTS = $(ratio "$b" "$lig")"
    summary+=("$line")
  done
done
echo
echo "| particles | round | cores | LIGGGHTS atoms per rank (max/min) | LIGGGHTS particle-steps/s | granflow threads particle-steps/s | granflow threads / LIGGGHTS | bound / LIGGGHTS | granflow particles per rank | granflow ranks particle-steps/s | granflow ranks / LIGGGHTS |"
echo "|---:|---:|---:|---|---:|---:|---:|---:|---|---:|---:|"
printf '%s\n' "${summary[@]}"
