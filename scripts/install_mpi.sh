#!/usr/bin/env bash
# What the feature `mpi` (crate granflow-parallel) needs from the system,
# installed from Debian's packages where it is missing: OpenMPI's headers
# and library (libopenmpi-dev), its launcher (openmpi-bin: mpirun) and
# libclang for the bindings rsmpi generates (libclang-dev).
set -euo pipefail
need=()
for pkg in libopenmpi-dev openmpi-bin libclang-dev; do
  dpkg -s "$pkg" >/dev/null 2>&1 || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "installing ${need[*]}"
  sudo_=""
  [ "$(id -u)" -ne 0 ] && sudo_=sudo
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq "${need[@]}" >/dev/null
fi
command -v mpirun >/dev/null
