#!/usr/bin/env bash
# Installs what building and testing warpgrasp needs, where it is missing: a Rust toolchain must
# already be there; cmake and libclang-dev (libclang for the qhull crate's bindgen, cmake for
# nlopt) come from Debian's packages; NumPy and SciPy (the grasp-quality reference test) from
# PyPI, or from Debian where pip may not install. Sourced by scripts/run.sh and scripts/test.sh; safe to run repeatedly.
set -euo pipefail

if ! command -v cargo >/dev/null 2>&1; then
    echo "error: cargo not found; install a Rust toolchain (1.95 or newer) with rustup first" >&2
    exit 1
fi

# Runs a command as root: directly when root, else through sudo.
as_root() {
    if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

missing=()
command -v cmake >/dev/null 2>&1 || missing+=(cmake)
dpkg -s libclang-dev >/dev/null 2>&1 || missing+=(libclang-dev)
if [ ${#missing[@]} -gt 0 ]; then
    echo "installing ${missing[*]} (Debian packages)" >&2
    as_root apt-get update -qq
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

if ! python3 -c "import numpy, scipy" >/dev/null 2>&1; then
    echo "installing numpy and scipy (Python packages)" >&2
    if ! python3 -m pip install --quiet numpy scipy; then
        as_root apt-get update -qq
        as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-numpy python3-scipy \
            >/dev/null
    fi
fi
