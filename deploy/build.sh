#!/usr/bin/env bash
# Installs dependencies (Debian 12) and builds liqsph in build/ (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keys on paths relative to the checkout, so a clone elsewhere (CI's) reuses objects.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
bash deploy/install-deps.sh
# ccache (when present) lets later builds, and builds in other folders, reuse objects.
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
cmake --build build -j "$(nproc)"
