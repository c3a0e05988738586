#!/usr/bin/env bash
# A coupled window of the full Wurster (45,000 particles, gas, spray and
# statistics) from its 5.5 s checkpoint (runs/wurster45k), four ways in
# each round on this machine's two cores: `granflow run` on one engine of
# 1 and 2 threads, and `mpirun granflow run` (feature `mpi`) on 1 rank of
# 1 thread and 2 ranks of 1 thread. Each prints summary.json's
# particle-steps per second of the coupled stepping (the checkpoint's
# reading apart) and its state hash (one for all). Every round printed,
# then one markdown table.
#
#   bash benches/ranks_wurster_window.sh [SECONDS] [ROUNDS]   (defaults 0.1 3)
set -euo pipefail
cd "$(dirname "$0")/.."
window=${1:-0.1}
rounds=${2:-3}
bash scripts/install_mpi.sh
cargo build --release -q --features mpi --bin granflow
ckpt=target/ckpt/wurster45k.ckpt
mkdir -p target/ckpt
[ -s "$ckpt" ] || gunzip -c runs/wurster45k/checkpoint.ckpt.gz > "$ckpt"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# The checkpoint is at the end of 5.0 s of statistics: the window runs on.
duration=$(python3 -c "print(5.0 + $window)")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A copy of the binary: a build during the rounds does not change it.
bin=$tmp/granflow
cp target/release/granflow "$bin"
rate() {
  python3 -c "import json; d = json.load(open('$1/summary.json')); print(f\"{d['particle_steps_per_s']:.4e} {d['state_hash']}\")"
}
# The stage timers of the window (the summary's `stage_wall_s` less the
# checkpoint's, which the restart carries on): the DEM's seconds and the
# rest's, so that each stage's speed-up over the ranks can be read apart.
stages() {
  python3 - "$1" "$2" <<'PY'
import json, sys
now = json.load(open(sys.argv[1] + "/summary.json"))["stage_wall_s"]
was = json.load(open(sys.argv[2]))["stage_wall_s"]
d = {k: now[k] - was.get(k, 0.0) for k in now}
dem = d.get("dem", 0.0)
print(f"stages: dem {dem:.1f} s, others {sum(d.values()) - dem:.1f} s ("
      + ", ".join(f"{k} {v:.1f}" for k, v in sorted(d.items()) if k != "dem") + ")")
PY
}
# The checkpoint's own timers: a restart that runs no step.
"$bin" run --restart "$ckpt" --duration 5.0 --out "$tmp/base" --quiet
rows=()
for r in $(seq 1 "$rounds"); do
  line=()
  for cfg in "0 1" "0 2" "1 1" "2 1"; do
    set -- $cfg
    out="$tmp/$r-$1-$2"
    if [ "$1" = 0 ]; then
      RAYON_NUM_THREADS=$2 "$bin" run --restart "$ckpt" --duration "$duration" --out "$out" --quiet
    else
      RAYON_NUM_THREADS=$2 mpirun --oversubscribe --bind-to none -np "$1" "$bin" run --restart "$ckpt" --duration "$duration" --out "$out" --quiet
    fi
    got=$(rate "$out")
    echo "round $r: $([ "$1" = 0 ] && echo "one engine" || echo "$1 rank(s)") x $2 thread(s): $(echo "$got" | awk '{print $1 " particle-steps/s, state hash " $2}')"
    echo "  $(stages "$out" "$tmp/base/summary.json")"
    line+=("$(echo "$got" | awk '{print $1}')")
  done
  ratio() { python3 -c "print(f'{$1 / $2:.2f}')"; }
  rows+=("| $r | ${line[0]} | ${line[1]} | ${line[2]} | ${line[3]} | $(ratio "${line[3]}" "${line[1]}") | $(ratio "${line[3]}" "${line[2]}") | $(ratio "${line[3]}" "${line[0]}") |")
done
echo
echo "| round | engine, 1 thread | engine, 2 threads | 1 rank x 1 thread | 2 ranks x 1 thread | 2 ranks / 2 threads | 2 ranks / 1 rank | 2 ranks / 1 thread |"
echo "|---:|---:|---:|---:|---:|---:|---:|---:|"
printf '%s\n' "${rows[@]}"
