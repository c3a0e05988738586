#!/usr/bin/env bash
# granflow vs OpenFOAM's icoFoam on the lid-driven cavity (Re = 1000 by
# default) on the same N x N mesh (one cell deep), same step and end time,
# in one run: wall time of both and the largest centre-line error of both
# against Ghia, Ghia & Shin (1982) (crates/verify/data/ghia_1982.csv), in units of
# the lid speed. granflow runs to its steady state (velocity change below
# 1e-5 per unit time) and icoFoam to the same time with the same step.
# icoFoam: PISO (2 correctors), Gauss linear (central) convection, Euler in
# time, PCG/DIC pressure to 1e-6. Not part of CI; needs
# `apt-get install openfoam`.
#
#   bash benches/peers/icofoam_cavity.sh [RE] [N]
set -euo pipefail
cd "$(dirname "$0")/../.."
re=${1:-1000}
n=${2:-64}
command -v icoFoam >/dev/null || { echo "icoFoam not installed (apt-get install openfoam)"; exit 1; }
cargo build --release --example cavity_run -q
gf=$(target/release/examples/cavity_run "$re" "$n" 80)
echo "$gf"
t_end=$(echo "$gf" | awk '{for (i=1;i<=NF;i++) if ($i=="time") print $(i+1)}')
dt=$(echo "$gf" | awk '{for (i=1;i<=NF;i++) if ($i=="dt") print $(i+1)}')
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/system" "$work/constant" "$work/0"
dz=$(python3 -c "print(1/$n)")
nu=$(python3 -c "print(1/$re)")
cat > "$work/system/blockMeshDict" <<IN
FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
convertToMeters 1;
vertices ( (0 0 0) (1 0 0) (1 1 0) (0 1 0) (0 0 $dz) (1 0 $dz) (1 1 $dz) (0 1 $dz) );
blocks ( hex (0 1 2 3 4 5 6 7) ($n $n 1) simpleGrading (1 1 1) );
edges ();
boundary (
  movingWall { type wall; faces ((3 7 6 2)); }
  fixedWalls { type wall; faces ((0 4 7 3) (2 6 5 1) (1 5 4 0)); }
  frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }
);
IN
cat > "$work/system/controlDict" <<IN
FoamFile { version 2.0; format ascii; class dictionary; object controlDict; }
application icoFoam; startFrom startTime; startTime 0; stopAt endTime; endTime $t_end;
deltaT $dt; writeControl runTime; writeInterval $t_end; purgeWrite 0;
writeFormat ascii; writePrecision 10; writeCompression off; timeFormat general; timePrecision 10; runTimeModifiable false;
IN
cat > "$work/system/fvSchemes" <<'IN'
FoamFile { version 2.0; format ascii; class dictionary; object fvSchemes; }
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes { default none; div(phi,U) Gauss linear; }
laplacianSchemes { default Gauss linear orthogonal; }
interpolationSchemes { default linear; }
snGradSchemes { default orthogonal; }
IN
cat > "$work/system/fvSolution" <<'IN'
FoamFile { version 2.0; format ascii; class dictionary; object fvSolution; }
solvers {
  p { solver PCG; preconditioner DIC; tolerance 1e-06; relTol 0.05; }
  pFinal { $p; relTol 0; }
  U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-05; relTol 0; }
}
PISO { nCorrectors 2; nNonOrthogonalCorrectors 0; pRefCell 0; pRefValue 0; }
IN
cat > "$work/constant/transportProperties" <<IN
FoamFile { version 2.0; format ascii; class dictionary; object transportProperties; }
nu [0 2 -1 0 0 0 0] $nu;
IN
cat > "$work/0/U" <<'IN'
FoamFile { version 2.0; format ascii; class volVectorField; object U; }
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField {
  movingWall { type fixedValue; value uniform (1 0 0); }
  fixedWalls { type noSlip; }
  frontAndBack { type empty; }
}
IN
cat > "$work/0/p" <<'IN'
FoamFile { version 2.0; format ascii; class volScalarField; object p; }
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField {
  movingWall { type zeroGradient; }
  fixedWalls { type zeroGradient; }
  frontAndBack { type empty; }
}
IN
set +u
# shellcheck disable=SC1091
source /usr/share/openfoam/etc/bashrc >/dev/null 2>&1 || true
set -u
(cd "$work" && blockMesh > log.blockMesh 2>&1)
start=$(date +%s.%N)
(cd "$work" && icoFoam > log.icoFoam 2>&1)
end=$(date +%s.%N)
last=$(cd "$work" && ls -d [0-9]* | sort -g | tail -1)
python3 - "$work/$last/U" "$n" "$re" "$(python3 -c "print($end - $start)")" crates/verify/data/ghia_1982.csv <<'PY'
import sys, re
path, n, Re, wall, ghia = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
txt = open(path).read()
body = txt[txt.index("internalField"):]
vals = re.findall(r"\(([-0-9.eE+]+) ([-0-9.eE+]+) ([-0-9.eE+]+)\)", body)[: n * n]
U = [(float(a), float(b)) for a, b, _ in vals]
h = 1.0 / n
def u_at(i, j): return U[j * n + i][0]
def v_at(i, j): return U[j * n + i][1]
# Centre lines: cell-centred values averaged across x = 0.5 (y = 0.5).
ys = [0.0] + [(j + 0.5) * h for j in range(n)] + [1.0]
us = [0.0] + [0.5 * (u_at(n // 2 - 1, j) + u_at(n // 2, j)) for j in range(n)] + [1.0]
xs = [0.0] + [(i + 0.5) * h for i in range(n)] + [1.0]
vs = [0.0] + [0.5 * (v_at(i, n // 2 - 1) + v_at(i, n // 2)) for i in range(n)] + [0.0]
def interp(X, Y, x):
    for k in range(1, len(X)):
        if X[k] >= x:
            t = (x - X[k - 1]) / (X[k] - X[k - 1]); return Y[k - 1] + t * (Y[k] - Y[k - 1])
    return Y[-1]
col = 2 if Re < 500 else 3
ue = ve = 0.0
for line in open(ghia):
    if line.startswith("#") or line.startswith("line"): continue
    f = line.strip().split(",")
    c, ref = float(f[1]), float(f[col])
    if c in (0.0, 1.0): continue
    if f[0] == "u": ue = max(ue, abs(interp(ys, us, c) - ref))
    else: ve = max(ve, abs(interp(xs, vs, c) - ref))
print(f"icoFoam  re {Re:g} n {n} wall_s {wall:.3f} u_err {ue:.5f} v_err {ve:.5f}")
PY
