#!/usr/bin/env bash
# Installs what the tests and the main job need on a fresh machine: Debian packages (libclang for the `fmi`
# crate, CalculiX, valgrind) and a local Python environment in .venv (FMPy, Pinocchio, pytest, ...).
# Idempotent: a second run only checks.
set -euo pipefail
cd "$(dirname "$0")/.."

need_apt=()
command -v ccx >/dev/null 2>&1 || need_apt+=(calculix-ccx)
command -v valgrind >/dev/null 2>&1 || need_apt+=(valgrind)
ls /usr/lib/llvm-*/lib/libclang.so* >/dev/null 2>&1 || need_apt+=(libclang-dev)  # libclang-cpp alone is not enough
ls /usr/lib/x86_64-linux-gnu/libtbb.so.12* >/dev/null 2>&1 || need_apt+=(libtbb12)  # ecospy's native library links TBB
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
if ! .venv/bin/python -c 'import fmpy, pinocchio, pytest, numpy, lxml, ecospy, libcosimpy, gmsh' >/dev/null 2>&1; then
    echo "setup: installing Python packages into .venv"
    .venv/bin/pip install -q --disable-pip-version-check -r scripts/requirements.txt
fi
