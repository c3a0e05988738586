#!/usr/bin/env bash
# Sensitivity variants of a developed full-scale run, as windows forked from
# one of its checkpoints (issue 16's table of what the numbers depend on):
#
#   bash runs/window_forks.sh SCENE CKPT STATS_T SPAN ROOT
#
# CKPT is the run's checkpoint at STATS_T s of statistics (a finished run's
# last checkpoint: STATS_T is its scene's duration). Into ROOT/ it writes
#   start/   the state at the window's start (a fork of zero steps: its
#            outputs are the checkpointed run's statistics so far);
#   base/    the scene itself for SPAN s from there (`--fork`, no key changed);
#   base2/   the base's next SPAN s, restarted from base/'s checkpoint: the
#            window-to-window scatter a variant's difference must exceed;
#   dt4/, beetstra/, centre/, ptol8/   the scene with one key changed (DEM
#            step 4e-6 s, Beetstra drag, the void fraction at the centre, the
#            pressure solve's relative tolerance 1e-8, against the
#            default 1e-6), each SPAN s
#            from the same state;
# then the table of the windows (benches/fork_window.rs) as ROOT/windows.md.
# Each run's log is ROOT/NAME.log. The runs go one after another (a second
# job on this 2-core machine halves the first).
set -euo pipefail
cd "$(dirname "$0")/.."
scene=${1:?scene}
ckpt=${2:?checkpoint}
t0=${3:?statistics time at the checkpoint (s)}
span=${4:?window (s)}
root=${5:?output root}
mkdir -p "$root"
cargo build --release -q --bin granflow
fw_bin=$(bash benches/bench_bin.sh fork_window)
bin=target/release/granflow
t1=$(python3 -c "print($t0 + $span)")
t2=$(python3 -c "print($t0 + 2 * $span)")
variant() { # name sed-expression
  sed "$2" "$scene" > "$root/$1.toml"
  if cmp -s "$scene" "$root/$1.toml"; then
    echo "$1: the expression $2 changed nothing in $scene" >&2
    exit 2
  fi
}
variant dt4 's/^dem_dt = 2.0e-6 /dem_dt = 4.0e-6 /'
variant beetstra 's/^drag = "gidaspow" /drag = "beetstra" /'
variant centre 's/^void_fraction = "divided"/void_fraction = "centre"/'
variant ptol8 's/^void_fraction = "divided"/void_fraction = "divided"\npressure_tolerance = 1.0e-8/'
run() { # name scene duration restart [--fork]
  local name=$1 sc=$2 dur=$3 from=$4
  shift 4
  echo "$(date -u +%H:%M:%S) $name: $sc from $from to $dur s of statistics"
  "$bin" run "$sc" --restart "$from" "$@" --duration "$dur" --out "$root/$name" --force --quiet \
    > "$root/$name.log" 2>&1
}
run start "$scene" "$t0" "$ckpt" --fork
run base "$scene" "$t1" "$ckpt" --fork
run base2 "$scene" "$t2" "$root/base/checkpoint.ckpt"
for v in dt4 ptol8 beetstra centre; do
  run "$v" "$root/$v.toml" "$t1" "$ckpt" --fork
done
"$fw_bin" \
  "base" "$root/start" "$root/base" \
  "base, the next window" "$root/base" "$root/base2" \
  "DEM step 4e-6 s" "$root/start" "$root/dt4" \
  "pressure tolerance 1e-8" "$root/start" "$root/ptol8" \
  "Beetstra drag" "$root/start" "$root/beetstra" \
  "void fraction at the centre" "$root/start" "$root/centre" > "$root/windows.md.tmp"
mv "$root/windows.md.tmp" "$root/windows.md"
echo "$(date -u +%H:%M:%S) done: $root/windows.md"
