#!/usr/bin/env bash
# Installs, builds and runs the demo dam-break case; prints where its results are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/build.sh
./build/clients/cli/liqsph run cases/dam-break.json --out out/dam-break
