#!/usr/bin/env bash
# Leak check of the FMUs under valgrind: CYCLES load (dlopen) / instantiate / initialise / step / FMU state /
# misuse / free / unload (dlclose) cycles, spread over the four packaged FMUs, by a small C host
# (fmu/tests/valgrind_host.c). Fails on any definite or indirect leak or memory error.
#
# Usage: scripts/valgrind_fmu.sh [CYCLES]   (default 1000; the Python test runs a reduced count, see
#        tests/python/test_fmu_valgrind.py). Needs target/release/biped-cosim and libbiped_cosim_fmu.so
#        (cargo build --release --workspace), valgrind and a C compiler.
set -euo pipefail
cd "$(dirname "$0")/.."
CYCLES="${1:-1000}"
BIN="${BIPED_COSIM_BIN:-target/release/biped-cosim}"
PY="${PYTHON:-.venv/bin/python}"
[ -x "$PY" ] || PY=python3
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

"$BIN" fmu --out "$WORK/fmus" >/dev/null
cc -O1 -g -o "$WORK/host" fmu/tests/valgrind_host.c -ldl
args=()
for v in 2 3; do
  for m in BipedGait KubirArm; do
    d="$WORK/x/fmi$v/$m"
    mkdir -p "$d"
    "$PY" -m zipfile -e "$WORK/fmus/fmi$v/$m.fmu" "$d"
    if [ "$v" = 2 ]; then
      token=$(grep -o 'guid="[^"]*"' "$d/modelDescription.xml" | head -1 | cut -d'"' -f2)
      so="$d/binaries/linux64/$m.so"; res="file://$d/resources"
    else
      token=$(grep -o 'instantiationToken="[^"]*"' "$d/modelDescription.xml" | head -1 | cut -d'"' -f2)
      so="$d/binaries/x86_64-linux/$m.so"; res="$d/resources/"
    fi
    args+=("$so" "$token" "$res" "$v")
  done
done
valgrind --quiet --leak-check=full --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect \
  --error-exitcode=1 "$WORK/host" "$CYCLES" "${args[@]}"
