#!/usr/bin/env bash
# Leak check of the FMUs under valgrind: CYCLES load (dlopen) / instantiate / initialise / step / FMU state /
# misuse / free / unload (dlclose) cycles, spread over the four packaged FMUs, by a small C host
# (fmu/tests/valgrind_host.c). Fails on any definite or indirect leak or memory error.
#
# Usage: scripts/valgrind_fmu.sh [CYCLES]   (default 1000; the Python test runs a reduced count, see
#        tests/python/test_fmu_valgrind.py). Needs target/release/biped-cosim and libbiped_cosim_fmu.so
#        (cargo build --release --workspace; BIPED_COSIM_FMU_LIB=PATH packages another library), valgrind
#        and a C compiler.
set -euo pipefail
cd "$(dirname "$0")/.."
CYCLES="${1:-1000}"
BIN="${BIPED_COSIM_BIN:-target/release/biped-cosim}"
PY="${PYTHON:-.venv/bin/python}"
[ -x "$PY" ] || PY=python3
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

# BIPED_COSIM_FMU_LIB: the FMI library to package (default: the one the CLI picks, README "Portability").
"$BIN" fmu --out "$WORK/fmus" ${BIPED_COSIM_FMU_LIB:+--lib "$BIPED_COSIM_FMU_LIB"} >/dev/null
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
# valgrind's own report goes to a log; its summary (heap, leaks, errors) is printed at the end, the whole log on
# failure.
status=0
valgrind --log-file="$WORK/valgrind.log" --leak-check=full --show-leak-kinds=definite,indirect \
  --errors-for-leak-kinds=definite,indirect --error-exitcode=1 "$WORK/host" "$CYCLES" "${args[@]}" || status=$?
if [ "$status" != 0 ]; then
  cat "$WORK/valgrind.log" >&2
fi
echo "valgrind summary:"
sed -n -e 's/^==[0-9]*== //' -e '/HEAP SUMMARY/,$p' "$WORK/valgrind.log" | grep -v '^$' \
  | grep -E 'in use at exit|total heap usage|definitely lost|indirectly lost|possibly lost|still reachable|suppressed|ERROR SUMMARY|All heap blocks were freed' || true
exit "$status"
