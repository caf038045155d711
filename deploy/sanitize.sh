#!/usr/bin/env bash
# The unit tests under AddressSanitizer and UndefinedBehaviorSanitizer, in a Debug build of
# their own (build-sanitize/, -O0 -g1: at -O1 the instrumented build took more than twice as
# long on 2 cores, which CI cannot spend), issue 13 §3. deploy/test.sh (so .ci/run) runs it
# after the Release suite; ccache makes later builds short.
#   bash deploy/sanitize.sh            the unit tests but the few that run long simulations
#   bash deploy/sanitize.sh --all      every unit test (about 20 minutes more on 2 cores)
#   bash deploy/sanitize.sh REGEX      the unit tests whose names match REGEX
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O0 -g1" -DCMAKE_C_FLAGS_DEBUG="-O0 -g1" \
  -DLIQSPH_SANITIZE=address,undefined "${launcher[@]}" >/dev/null
cmake --build build-sanitize -j"$(nproc)" --target unit_tests_without_daemon
cd build-sanitize
# OpenMP's runtime keeps threads alive at exit; leak reports there are not ours.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive
# Tests that run whole simulations for minutes under the sanitizers at -O0 (50 to 100 times
# their Release time; 1 to 9 minutes each); the Release suite runs them, and the others here
# cover the same code (checkpoint write and read, the neighbour search in 2D, the HDF5 layout
# on the io sample; the strain-rate pass and the symmetric and cluster pair loops in 2D, their
# periodic images on the Poiseuille channel rather than the doubly periodic vortex too; the
# event log on the sink calls alone). --all runs them too.
long='^(Resume\.|SimulationState\..*BitIdentically|NeighbourSearch\.MatchesBruteForce3D|io_layout_real_runs|StrainSymmetry\.MatchesTheGatherIn3D|ClusterPairs\.MatchesEveryPairLoopIn3D|PairSymmetry\.MatchesEveryPairLoopIn3D|(ClusterPairs|PairSymmetry|StrainSymmetry)\..*DoublyPeriodicVortex|EventLog\.AWholeRun)'
# the two that start liqsphd, which this tree does not build (tests/CMakeLists.txt)
daemon='^(CliHelp\.|OpenMpEnv\.|cli_help_test_NOT_BUILT|openmp_env_test_NOT_BUILT)'
case "${1:-}" in
  --all) ctest -L unit -E "$daemon" -j"$(nproc)" --output-on-failure --timeout 3600 ;;
  "") ctest -L unit -E "$long|$daemon" -j"$(nproc)" --output-on-failure --timeout 900 ;;
  *) ctest -L unit -R "$1" -E "$daemon" -j"$(nproc)" --output-on-failure --timeout 3600 ;;
esac
