#!/usr/bin/env bash
# Installs dependencies (Debian 12) and builds liqsph in build/ (Release).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
