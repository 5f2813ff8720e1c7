#!/usr/bin/env bash
# Installs what building and testing warpgrasp needs, where it is missing: a Rust toolchain must
# already be there; cmake and libclang-dev (libclang for the qhull crate's bindgen, cmake for
# nlopt) come from Debian's packages; NumPy, SciPy, pandas, pyarrow and matplotlib from PyPI into
# the virtual environment target/pyenv.
# Sourced by scripts/run.sh, scripts/test.sh and scripts/bench-quality.sh (from the repository
# root), which call `wait_for_python` before they need Python; safe to run repeatedly.
# Also settles the build of qhull-sys (see the end).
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

# NumPy and SciPy (the grasp-quality reference test), pandas, pyarrow and matplotlib
# (scripts/analyze.py and its test), in a virtual environment (Debian's Python refuses
# system-wide pip installs); the tests find it through WARPGRASP_PYTHON. Installed in the
# background, while cargo builds (the download and install took about 50 s alone here):
# `wait_for_python` waits for it and fails with pip's log if it failed.
pyenv="$(pwd)/target/pyenv"
export WARPGRASP_PYTHON="$pyenv/bin/python"
python_log="$(pwd)/target/pyenv-install.log"
python_pid=""
install_python() {
    if ! python3 -m venv "$pyenv" >/dev/null 2>&1; then
        as_root apt-get update -qq
        as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv >/dev/null
        python3 -m venv "$pyenv"
    fi
    # Byte-compiled by compileall on every core rather than by pip on one (41 s against 52 s).
    "$pyenv/bin/python" -m pip install --quiet --no-compile numpy scipy pandas pyarrow matplotlib
    "$pyenv/bin/python" -m compileall -q -j 0 "$pyenv/lib" >/dev/null
}
if ! "$WARPGRASP_PYTHON" -c "import numpy, scipy, pandas, pyarrow, matplotlib" >/dev/null 2>&1; then
    echo "installing numpy, scipy, pandas, pyarrow and matplotlib into $pyenv (in the background; log: $python_log)" >&2
    mkdir -p target
    install_python >"$python_log" 2>&1 &
    python_pid=$!
fi
wait_for_python() {
    if [ -n "$python_pid" ]; then
        if ! wait "$python_pid"; then
            echo "error: installing the Python packages failed; pip's log ($python_log):" >&2
            cat "$python_log" >&2
            exit 1
        fi
        python_pid=""
    fi
}

# qhull-sys's build script writes a header into its own output folder and then watches it
# (rerun-if-changed), so the second cargo command after a clean build runs it again and rebuilds
# qhull and warpgrasp above it (about 2 minutes here). Built once here, first, it is the next
# command (the main build) that runs it again, before it builds the crates above it once; every
# later command finds it fresh.
cargo build --release --locked --quiet -p qhull-sys
