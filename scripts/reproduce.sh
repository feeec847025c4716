#!/usr/bin/env bash
# The main job: builds the CLI and the FMUs, reproduces the seeds' studies into out/ and writes out/report.md.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out}
cargo build --release --workspace
BIN=target/release/biped-cosim
mkdir -p "$OUT"
for n in 1 2 3; do
    "$BIN" gait --experiment "$n" --out "$OUT/gait/experiment$n"
done
"$BIN" arm load-torque --out "$OUT/arm/load_torque"
"$BIN" arm servo --out "$OUT/arm/servo"
"$BIN" deflection --out "$OUT/deflection"
"$BIN" fmu --out "$OUT/fmus"
# --- cosim payload (issue 6 item 1): the payload study through the packaged KubirArm FMU ---
"$BIN" cosim payload --out "$OUT/cosim_payload"
# --- end cosim payload ---
python3 scripts/report.py "$OUT"
echo "reproduce: results in $OUT/ (start with $OUT/report.md)"
