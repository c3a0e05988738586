#!/usr/bin/env bash
# The STL meshes of scenes/wurster_stl.toml and wurster_stl_quick.toml:
# the analytic Wurster chamber and draft tube, revolved by `granflow stl`
# (192 segments around, at most 5 mm along each meridian).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --bin granflow
bin=target/release/granflow
"$bin" stl scenes/wurster.toml --out scenes/stl/wurster --around 192 --step 0.005
"$bin" stl scenes/wurster_quick.toml --out scenes/stl/wurster_quick --around 128 --step 0.005
