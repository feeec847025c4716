#!/usr/bin/env bash
# The main job: builds the CLI and the FMUs, reproduces the studies of both papers into out/ and writes out/report.md (`biped-cosim report`).
# Each study's wall time and peak resident memory go to OUT/usage.txt (when /usr/bin/time exists).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out}
cargo build --release --workspace
# the peers (the masters ecospy, libcosimpy) and cargo-zigbuild live in .venv; idempotent
./scripts/setup.sh
# the FMI library the FMUs ship, linked against glibc 2.28 (README, "Portability"); without it they carry the
# host build, which needs this machine's glibc, and say so here
./scripts/build_fmu.sh || echo "reproduce: WARNING: the glibc 2.28 build of the FMI library failed (above): the FMUs carry the host build"
BIN=target/release/biped-cosim
mkdir -p "$OUT"
: > "$OUT/usage.txt"
START=$(date +%s)
run() {
    if [ -x /usr/bin/time ]; then
        /usr/bin/time -f "%e s, %M KiB peak: ${*#"$BIN" }" -a -o "$OUT/usage.txt" "$@"
    else
        "$@"
    fi
}
for n in 1 2 3; do
    run "$BIN" gait --experiment "$n" --out "$OUT/gait/experiment$n"
done
run "$BIN" gait --config data/walks/carry.toml --out "$OUT/gait/carry"
run "$BIN" arm load-torque --out "$OUT/arm/load_torque"
run "$BIN" arm servo --out "$OUT/arm/servo"
run "$BIN" deflection --out "$OUT/deflection"
run "$BIN" fmu --out "$OUT/fmus"
# --- cosim payload (issue 6 item 1): the payload study through the packaged KubirArm FMU ---
run "$BIN" cosim payload --out "$OUT/cosim_payload"
# --- end cosim payload ---
# --- begin: walking system as SSP in existing masters (issue 6 item 2) ---
# the SSP of experiment 1 with 10 kg, its trunk re-planned against the arms (the correction ships inside)
run "$BIN" ssp --replan 12 --out "$OUT/ssp"
run "$BIN" cosim system --config data/walks/carry.toml --replan 2 --master ecospy --out "$OUT/cosim_system/carry"
for n in 1 2 3; do
    run "$BIN" cosim system --experiment "$n" --replan 12 --master ecospy --out "$OUT/cosim_system/experiment$n"
done
run "$BIN" cosim system --experiment 1 --replan 12 --master libcosim --out "$OUT/cosim_system/experiment1_libcosim"
# --- end: walking system as SSP ---
echo "$(( $(date +%s) - START )) s after the build" > "$OUT/timing.txt"
"$BIN" report "$OUT"
echo "reproduce: results in $OUT/ (start with $OUT/report.md)"
