#!/usr/bin/env bash
# Installs, builds and runs every test (unit, validation, service), two at a time, one OpenMP
# thread each so that concurrent tests do not fight over the cores; then the fuzzers, and the
# unit tests under the address and undefined-behaviour sanitizers.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/build.sh
cd build
# the Slurm executor's tests (ctest -L slurm) bring up a local cluster, which needs root
[ "$(id -u)" = 0 ] || echo "note: not root: the Slurm tests (ctest -L slurm) will skip (deploy/slurm-local.sh needs root)"
# deploy/install-deps.sh installed the browser and ParaView: here a skipped browser test is a failure
LIQSPH_REQUIRE_BROWSER=1 OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive ctest -j "$(nproc)" --output-on-failure --timeout 900
bash ../deploy/fuzz.sh  # the libFuzzer targets (tests/fuzz), FUZZ_SECONDS (default 60) each
bash ../deploy/sanitize.sh  # the unit tests again under ASan and UBSan (Debug, build-sanitize/)
