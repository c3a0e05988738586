#!/usr/bin/env bash
# Restitution of two of the paper's particles (e = 0.8 requested, dt 2e-6 s) in
# LIGGGHTS 3.8 and granflow-contact, at 1 and 11 m/s and 8 phases of the
# contact start within a step, in one run. LIGGGHTS lets the normal force turn
# attractive at the end of a contact; granflow never does, so its Tsuji
# configuration (half-step velocity, pointwise damping, as LIGGGHTS) drifts
# up, and its default (no-attraction mapping) comes back to 0.8.
# Not part of CI; needs `apt-get install liggghts`.
#
#   bash benches/peers/liggghts_restitution.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v liggghts >/dev/null || { echo "liggghts not installed (apt-get install liggghts)"; exit 1; }
pr_bin=$(bash benches/bench_bin.sh pair_restitution_table)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
lig() { # v phase -> e
  local v=$1 phase=$2
  local z
  z=$(python3 -c "print(f'{0.0015 + 0.5 * $v * $phase * 2e-6:.15e}')")
  cat > "$work/in.pair" <<IN
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block -0.01 0.01 -0.01 0.01 -0.01 0.01 units box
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
create_atoms 1 single 0 0 -$z units box
create_atoms 1 single 0 0 $z units box
set group all density 1500 diameter 0.003
velocity all set 0 0 0 units box
set atom 1 vz $(python3 -c "print(0.5 * $v)")
set atom 2 vz $(python3 -c "print(-0.5 * $v)")
fix integr all nve/sphere
variable v1 equal vz[1]
variable v2 equal vz[2]
run 300
print "RESULT \${v1} \${v2}"
IN
  (cd "$work" && liggghts -in in.pair -log none -echo none) | awk -v v="$v" '/^RESULT/ {printf "%.6f", ($3 - $2) / v}'
}
printf "%-5s %-6s %-10s %-34s %s\n" v phase LIGGGHTS "granflow Tsuji, LIGGGHTS-like step" "granflow default"
"$pr_bin" | tail -n +2 | while read -r v phase tsuji def; do
  printf "%-5s %-6s %-10s %-34s %s\n" "$v" "$phase" "$(lig "$v" "$phase")" "$tsuji" "$def"
done
