#!/usr/bin/env bash
# The main job: builds the FMUs and reproduces the seeds' studies into out/ (see README).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out}
cargo build --release --workspace
BIN=target/release/biped-cosim
mkdir -p "$OUT"
for n in 1 2 3; do
    "$BIN" gait --experiment "$n" --out "$OUT/gait/experiment$n"
done
echo "reproduce: results in $OUT/"
