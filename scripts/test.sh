#!/usr/bin/env bash
# The whole test suite on a fresh clone: set-up, fmt and clippy, Rust tests (release profile, so the same build
# serves the FMU binaries), then the Python host/peer tests (FMPy, Pinocchio, CalculiX) in tests/python.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh

cargo fmt --all -- --check
cargo clippy --workspace --all-targets -q -- -D warnings
cargo build --release --workspace
cargo nextest run --release --workspace --no-fail-fast

# Host and peer tests use the release binaries built above.
.venv/bin/python -m pytest -q tests/python
