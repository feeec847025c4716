#!/usr/bin/env bash
# Installs what the tests and the main job need on a fresh machine: Debian packages (libclang for the `fmi`
# crate, CalculiX, valgrind, Chromium) and a local Python environment in .venv (FMPy, Pinocchio, pytest, ...).
# Idempotent: a second run only checks.
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
command -v ccx >/dev/null 2>&1 || need_apt+=(calculix-ccx)
command -v valgrind >/dev/null 2>&1 || need_apt+=(valgrind)
ls /usr/lib/llvm-*/lib/libclang.so* >/dev/null 2>&1 || need_apt+=(libclang-dev)  # libclang-cpp alone is not enough
ls /usr/lib/x86_64-linux-gnu/libtbb.so.12* >/dev/null 2>&1 || need_apt+=(libtbb12)  # ecospy's native library links TBB
command -v chromium >/dev/null 2>&1 || need_apt+=(chromium)  # headless WebGL test of the walk viewer (tests/python/test_view.py)
command -v objdump >/dev/null 2>&1 || need_apt+=(binutils)  # objdump -T: the glibc check of the FMU binaries
ls /usr/lib/x86_64-linux-gnu/libGLU.so.1* >/dev/null 2>&1 || need_apt+=(libglu1-mesa libxcursor1 libxinerama1 libxft2)  # the gmsh wheel's libgmsh links them
if [ ${#need_apt[@]} -gt 0 ]; then
    echo "setup: installing Debian packages: ${need_apt[*]}"
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need_apt[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
    echo "setup: creating .venv"
    python3 -m venv .venv
fi
if ! .venv/bin/python -c 'import fmpy, pinocchio, pytest, numpy, lxml, ecospy, libcosimpy, PIL, gmsh' >/dev/null 2>&1; then
    echo "setup: installing Python packages into .venv"
    .venv/bin/pip install -q --disable-pip-version-check -r scripts/requirements.txt
fi
# The glibc 2.28 build of the FMI library (scripts/build_fmu.sh) and the fmucontainer host test: cargo-zigbuild
# (with zig from the ziglang package) and fmu-manipulation-toolbox, from PyPI into .venv.
if [ ! -x .venv/bin/cargo-zigbuild ] || ! .venv/bin/python -c 'import ziglang, fmu_manipulation_toolbox' >/dev/null 2>&1; then
    echo "setup: installing cargo-zigbuild and fmu-manipulation-toolbox into .venv"
    .venv/bin/pip install -q --disable-pip-version-check -r scripts/requirements.txt
fi
# Its Rust target is the host's own (x86_64-unknown-linux-gnu, glibc version chosen by zig): rustup only checks.
if command -v rustup >/dev/null 2>&1 && ! rustup target list --installed | grep -qx x86_64-unknown-linux-gnu; then
    rustup target add x86_64-unknown-linux-gnu \
        || echo "setup: WARNING: rustup target add x86_64-unknown-linux-gnu failed; scripts/build_fmu.sh will fail"
fi
