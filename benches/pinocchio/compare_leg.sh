#!/usr/bin/env bash
# Side-by-side timing of one leg's RNEA and mass matrix: biped-cosim (criterion, benches/gait.rs) against
# Pinocchio's C++ rnea/crba on the same URDF, built from the pip `pin` wheel's headers and libraries
# (cmeel.prefix; needs apt libeigen3-dev, pip cmeel-eigen cmeel-urdfdom-headers; no -march=native, which
# crashes against the prebuilt libraries). Prints medians and ratios. Run after ./scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q
PY=.venv/bin/python
PREFIX=$($PY -c "import site; print(site.getsitepackages()[0])")/cmeel.prefix
WORK=$(mktemp -d)
target/release/biped-cosim urdf leg > "$WORK/leg.urdf"
$PY -c "import pinocchio as pin, sys; m = pin.buildModelFromUrdf(sys.argv[1]); m.saveToText(sys.argv[2])" "$WORK/leg.urdf" "$WORK/leg.txt"
g++ -O3 -DNDEBUG -std=c++17 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -I"$PREFIX/include" -I/usr/include/eigen3 benches/pinocchio/leg_bench.cpp \
    -L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -lpinocchio_default -lboost_serialization -o "$WORK/leg_bench" 2> "$WORK/build.log" ||
    { tail -20 "$WORK/build.log"; exit 1; }
"$WORK/leg_bench" "$WORK/leg.txt" | tee "$WORK/pin.txt"
cargo bench -q --bench gait -- 'leg_' --warm-up-time 1 --measurement-time 5 2>/dev/null | tee "$WORK/ours.txt" | grep -E "^leg_|time:"
median() { grep -A1 "^$1" "$WORK/ours.txt" | grep -o 'time: *\[[^]]*\]' | awk '{print $4, $5}'; }
to_ns() { awk -v v="$1" -v u="$2" 'BEGIN { f = (u == "ns") ? 1 : (u == "µs" || u == "us") ? 1000 : (u == "ms") ? 1e6 : 1; printf "%.1f", v * f }'; }
for k in rnea:leg_rnea crba:leg_mass_matrix; do
    p=$(grep "pinocchio_${k%%:*}_ns" "$WORK/pin.txt" | awk '{print $2}')
    read -r v u <<< "$(median "${k##*:}")"
    o=$(to_ns "$v" "$u")
    awk -v o="$o" -v p="$p" -v n="${k%%:*}" 'BEGIN { printf "%s: biped-cosim %.1f ns, pinocchio %.1f ns, ratio %.2f\n", n, o, p, o / p }'
done
