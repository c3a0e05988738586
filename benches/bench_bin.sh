#!/usr/bin/env bash
# Builds the plain bench binary NAME (a `[[bench]]` with `harness = false`
# in Cargo.toml, release profile) of the root package or of PACKAGE and
# prints its path, for the scripts that run it with their own arguments:
#
#   bin=$(bash benches/bench_bin.sh dem_poured_bed_timing)
#   bin=$(bash benches/bench_bin.sh gas_bed_timing granflow-gas)
set -euo pipefail
cd "$(dirname "$0")/.."
name=${1:?usage: bench_bin.sh NAME [PACKAGE]}
package=()
[ -n "${2:-}" ] && package=(-p "$2")
cargo bench -q "${package[@]}" --no-run --bench "$name" --message-format=json 2>/dev/null |
  python3 -c '
import json, sys
name = sys.argv[1]
paths = [m["executable"] for m in map(json.loads, sys.stdin)
         if m.get("reason") == "compiler-artifact" and m.get("executable")
         and m["target"]["name"] == name]
if not paths:
    sys.exit(f"bench_bin.sh: no bench binary {name!r} was built")
print(paths[-1])
' "$name"
