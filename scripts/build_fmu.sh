#!/usr/bin/env bash
# Builds the FMI library that the FMUs ship, linked against glibc 2.28 so that they load on RHEL 8, Debian 10,
# Ubuntu 20.04 and later (README, "Portability"): cargo-zigbuild with zig as the linker, target
# x86_64-unknown-linux-gnu.2.28, into target/x86_64-unknown-linux-gnu/release/libbiped_cosim_fmu.so. The CLI
# and the tests package this build over the host build target/release/libbiped_cosim_fmu.so while it is at
# least as new (biped_cosim::cosim::package::default_cdylib). Run by scripts/test.sh; cargo-zigbuild and zig
# come from .venv (scripts/setup.sh installs them from PyPI).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/cargo-zigbuild ]; then
    echo "build_fmu: .venv/bin/cargo-zigbuild missing: run scripts/setup.sh" >&2
    exit 1
fi
# cargo-zigbuild runs zig as `python -m ziglang` (the .venv's python, which has the ziglang package) when no
# zig is on PATH.
CARGO_ZIGBUILD_PYTHON_PATH="$PWD/.venv/bin/python" .venv/bin/cargo-zigbuild zigbuild --release \
    -p biped-cosim-fmu --lib --target x86_64-unknown-linux-gnu.2.28
# The library now matches the sources: mark it newer than a host build that cargo linked since (packaging takes the
# newer of the two), also when cargo-zigbuild found nothing to rebuild.
touch target/x86_64-unknown-linux-gnu/release/libbiped_cosim_fmu.so
