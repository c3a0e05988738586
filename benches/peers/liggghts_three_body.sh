#!/usr/bin/env bash
# The three-body drop of `restitution-in-bed`: one of the paper's particles
# falling at v onto another resting on a rigid plate (gravity on, the resting
# particle at its static overlap, a plate of the particles' material, e = 0.8, mu = 0.1, dt 2e-6 s), in LIGGGHTS
# 3.8 and granflow, in one run. Prints, per (v, phase), the pair restitution
# (relative normal velocity when the first pair contact ends over the one
# when it began) and the dropped particle's velocity after 400 steps over v,
# from both engines. Not part of CI; needs `apt-get install liggghts`.
#
#   bash benches/peers/liggghts_three_body.sh > crates/verify/data/liggghts_three_body.csv
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v liggghts >/dev/null || { echo "liggghts not installed (apt-get install liggghts)" >&2; exit 1; }
tb_bin=$(bash benches/bench_bin.sh three_body_drop_table)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Static overlap of the resting particle on a plate of the same material
# (LIGGGHTS's wall/gran takes the atom type's): m g = 4/3 E* sqrt(R) d^1.5,
# E* = E / (2 (1 - nu^2)) with E = 2 G (1 + nu) = 2.5e8, nu = 0.25.
read -r zlow < <(python3 -c "
import math
r=1.5e-3; m=4/3*math.pi*r**3*1500; es=2.5e8/(2*(1-0.25**2))
d=(m*9.81/(4/3*es*math.sqrt(r)))**(2/3)
print(f'{r-d:.15e}')")
lig() { # v phase -> "pair_e rebound"
  local v=$1 phase=$2
  local zup
  zup=$(python3 -c "print(f'{$zlow + 3e-3 + $v * 2e-6 * $phase:.15e}')")
  cat > "$work/in.drop" <<IN
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block -0.02 0.02 -0.02 0.02 -0.02 0.02 units box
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
fix plate all wall/gran model hertz tangential history primitive type 1 zplane 0.0
create_atoms 1 single 0 0 $zlow units box
create_atoms 1 single 0 0 $zup units box
set group all density 1500 diameter 0.003
velocity all set 0 0 0 units box
set atom 2 vz -$v
fix grav all gravity 9.81 vector 0 0 -1
fix integr all nve/sphere
variable gap equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2+(z[2]-z[1])^2)-0.003
variable v1 equal vz[1]
variable v2 equal vz[2]
thermo_style custom step v_gap v_v1 v_v2
thermo_modify format float %.15e
thermo 1
run 400
IN
  (cd "$work" && liggghts -in in.drop -log none -echo none </dev/null) | awk -v v="$v" '
    $1 ~ /^[0-9]+$/ && NF == 4 {
      if (!was && $2 < 0) { vin = -(pv2 - pv1); was = 1 }
      else if (was && $2 >= 0 && !done) { e = ($4 - $3) / vin; done = 1 }
      pv1 = $3; pv2 = $4; last = $4
    }
    END { printf "%.6f %.6f\n", e, last / v }'
}
echo "v,phase,liggghts_pair_e,liggghts_rebound,granflow_like_pair_e,granflow_like_rebound,granflow_pair_e,granflow_rebound"
"$tb_bin" | tail -n +2 | while read -r v phase a b c d; do
  read -r le lr < <(lig "$v" "$phase")
  echo "$v,$phase,$le,$lr,$a,$b,$c,$d"
done
