#!/usr/bin/env bash
# Scaling study: fea (examples/scaling.rs) and CalculiX on identical clamped hex20 bars, one size per process.
# Prints CSV: code,nodes,equations,solver,wall_s,peak_rss_mib,tip_uy_m. Usage: fea/benches/compare_calculix.sh
# [SIZES...] with sizes like 20x4x4 (default four sizes). Needs ccx (scripts/setup.sh) and GNU time.
set -euo pipefail
cd "$(dirname "$0")/../.."
: "${CARGO_TARGET_DIR:=target}"
cargo build --release -q -p fea --example scaling
BIN="$CARGO_TARGET_DIR/release/examples/scaling"
SIZES=("$@"); [ ${#SIZES[@]} -gt 0 ] || SIZES=(20x4x4 40x8x8 60x12x12 80x16x16)
W=$(mktemp -d)
echo "code,nodes,equations,solver,wall_s,peak_rss_mib,tip_uy_m"
for s in "${SIZES[@]}"; do
    IFS=x read -r nx ny nz <<<"$s"
    line=$("$BIN" hex20 "$nx" "$ny" "$nz" auto "$W/bar.inp")
    IFS=, read -r _ nodes neq _ solver ta ts rss uy <<<"$line"
    echo "fea,$nodes,$neq,$solver,$(echo "$ta + $ts" | bc -l),$rss,$uy"
    ( cd "$W" && /usr/bin/time -f "%e %M" -o time.txt ccx bar >ccx.log 2>&1 ) || { echo "ccx,$nodes,$neq,SPOOLES,failed,,"; continue; }
    read -r wall kb <"$W/time.txt"
    uy=$(awk '/displacements/ {on = ($0 ~ /N_TIP /)} on && NF == 4 {s += $3; n++} END {printf "%.9e", s / n}' "$W/bar.dat")
    echo "ccx,$nodes,$neq,default,$wall,$((kb / 1024)),$uy"
done
rm -rf "$W"
