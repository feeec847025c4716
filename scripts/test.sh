#!/usr/bin/env bash
# The whole test suite on a fresh clone: set-up, fmt and clippy, Rust tests (release profile, so the same build
# serves the FMU binaries), then the Python host/peer tests (FMPy, Pinocchio, CalculiX) in tests/python.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh

cargo fmt --all -- --check
cargo clippy --workspace --all-targets -q -- -D warnings
cargo build --release --workspace
# cargo-nextest runs each test in its own process (a crashing FMU test cannot take the others down); where it is
# not installed, cargo's own runner runs the same tests.
if cargo nextest --version >/dev/null 2>&1; then
    tests=(cargo nextest run --release --workspace)
else
    echo "test: cargo-nextest not found (cargo install --locked cargo-nextest); running cargo test instead"
    tests=(cargo test --release --workspace)
fi
"${tests[@]}" --no-run  # (nextest refuses --no-fail-fast with --no-run)
# The FMI library the FMUs ship, linked against glibc 2.28 (README, "Portability"); packaging takes it over the
# host build while it is at least as new, hence after every build above. If it cannot be built, the FMUs carry
# the host build and tests/fmu_glibc.rs fails, naming the symbols.
./scripts/build_fmu.sh || echo "test: WARNING: the glibc 2.28 build of the FMI library failed (above): the FMUs carry the host build, tests/fmu_glibc.rs will fail"
"${tests[@]}" --no-fail-fast

# Host and peer tests use the release binaries built above.
.venv/bin/python -m pytest -q tests/python
