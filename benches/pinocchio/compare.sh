#!/usr/bin/env bash
# Side-by-side timing of RNEA and the mass matrix (CRBA) on two robots, biped-cosim against Pinocchio C++ on the
# same URDF and at the same state:
#   leg — one 6-DOF leg of Kim & Kim, "A study on the motion trajectory planning and dynamic simulation of biped
#         walking robot" (`biped-cosim urdf leg`, fixed at the foot; criterion benches leg_rnea, leg_mass_matrix
#         of benches/gait.rs);
#   arm — the 5-DOF KUBIR-2 arm of Lim, "Two Arms Design and Dynamic Analysis of Biped Walking Robot", 2007
#         (`biped-cosim urdf arm`; benches arm_rnea, arm_mass_matrix of benches/arm.rs).
# Pinocchio is built from the pip `pin` wheel's headers and libraries (cmeel.prefix) with Debian's Eigen
# (apt libeigen3-dev); no -march=native, which crashes against the prebuilt libraries. The two sides run
# interleaved, ROUNDS times (default 3), on the same machine. Prints, per round and as the median over the rounds,
# every time and ratio (biped-cosim / Pinocchio), and first the largest differences of the torques and the mass
# matrix between the two (a fast kernel that computes something else is worthless). Run after ./scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROUNDS=${ROUNDS:-3}
PY=.venv/bin/python
[ -x "$PY" ] || PY=${BIPED_COSIM_PYTHON:?no .venv/bin/python: run ./scripts/setup.sh or set BIPED_COSIM_PYTHON}
[ -d /usr/include/eigen3 ] || { echo "compare.sh: needs Eigen's headers in /usr/include/eigen3 (apt-get install libeigen3-dev)" >&2; exit 1; }
PREFIX=$($PY -c "import site; print(site.getsitepackages()[0])")/cmeel.prefix
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
cargo build --release -q
cargo bench -q --no-run --bench gait --bench arm 2> /dev/null
g++ -O3 -DNDEBUG -std=c++17 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -I"$PREFIX/include" -I/usr/include/eigen3 benches/pinocchio/bench.cpp \
    -L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -lpinocchio_default -lboost_serialization -o "$WORK/bench" 2> "$WORK/build.log" ||
    { tail -20 "$WORK/build.log"; exit 1; }
for robot in leg arm; do
    target/release/biped-cosim urdf $robot > "$WORK/$robot.urdf"
    $PY -c "import pinocchio as pin, sys; pin.buildModelFromUrdf(sys.argv[1]).saveToText(sys.argv[2])" "$WORK/$robot.urdf" "$WORK/$robot.txt"
done
# The states of benches/gait.rs (leg) and benches/arm.rs (arm); gravity of the leg (9.81) and of the arm data
# (data/kubir2.toml, 9.80665). The agreement check below fails if these drift apart from the benches.
LEG=(-9.81 1.55,0.2,1.1,0.01,1.3,-0.02 0.3,-1.0,2.0,0.1,-0.5,0.2 -3.0,5.0,1.0,0.4,2.0,-1.0)
ARM=(-9.80665 0.3,-0.4,0.5,1.2,0.7 0.5,-1.0,0.8,0.3,-0.6 1.0,2.0,-1.5,0.5,3.0)
criterion_median() { $PY -c "import json, sys; print(json.load(open(sys.argv[1]))['median']['point_estimate'])" "target/criterion/$1/new/estimates.json"; }
CRIT=(--warm-up-time 1 --measurement-time 4 --noplot)
for r in $(seq 1 "$ROUNDS"); do
    "$WORK/bench" "$WORK/leg.txt" "${LEG[@]}" > "$WORK/pin_leg_$r.txt"
    cargo bench -q --bench gait -- '^leg_(rnea|mass_matrix)$' "${CRIT[@]}" > /dev/null 2> "$WORK/ours_leg.txt"
    for k in leg_rnea leg_mass_matrix; do criterion_median $k > "$WORK/$k.$r"; done
    "$WORK/bench" "$WORK/arm.txt" "${ARM[@]}" > "$WORK/pin_arm_$r.txt"
    cargo bench -q --bench arm -- '^arm_(rnea|mass_matrix)$' "${CRIT[@]}" > /dev/null 2> "$WORK/ours_arm.txt"
    for k in arm_rnea arm_mass_matrix; do criterion_median $k > "$WORK/$k.$r"; done
done
$PY - "$WORK" "$ROUNDS" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PYEOF'
import statistics, sys
work, rounds, load = sys.argv[1], int(sys.argv[2]), sys.argv[3]

def fields(path):
    out = {}
    for line in open(path):
        parts = line.split()
        try:
            out[parts[0]] = [float(x) for x in parts[1:]]
        except (IndexError, ValueError):
            pass  # criterion's own lines
    return out

print("agreement at the bench state (biped-cosim against Pinocchio):")
for robot in ("leg", "arm"):
    pin, ours = fields(f"{work}/pin_{robot}_1.txt"), fields(f"{work}/ours_{robot}.txt")
    for key, unit in (("tau", "N m"), ("mass_matrix", "kg m^2")):
        p, o = pin[key], ours[f"{robot}_{key}"]
        assert len(p) == len(o), f"{robot} {key}: {len(o)} values against Pinocchio's {len(p)}"
        d = max(abs(a - b) for a, b in zip(p, o))
        print(f"  {robot} {key}: max |difference| {d:.2e} {unit} (largest |value| {max(map(abs, p)):.3g})")
        if d > 1e-9:
            sys.exit(f"{robot} {key} differ from Pinocchio by {d:.3e}: not the same model or state")
print(f"times (ns; criterion median of biped-cosim, median of 15 x 200000 calls of Pinocchio), load average {load}:")
ratios = {}
for robot in ("leg", "arm"):
    for alg, bench in (("rnea", "rnea"), ("crba", "mass_matrix")):
        name = f"{robot} {alg}"
        for r in range(1, rounds + 1):
            p = fields(f"{work}/pin_{robot}_{r}.txt")[f"pinocchio_{alg}_ns"][0]
            o = float(open(f"{work}/{robot}_{bench}.{r}").read())
            ratios.setdefault(name, []).append((o, p, o / p))
            print(f"  round {r} {name}: biped-cosim {o:.1f}, pinocchio {p:.1f}, ratio {o / p:.2f}")
print("medians over the rounds:")
for name, rs in ratios.items():
    o, p, q = (statistics.median(x[k] for x in rs) for k in range(3))
    print(f"  {name}: biped-cosim {o:.1f} ns, pinocchio {p:.1f} ns, ratio {q:.2f}")
PYEOF
