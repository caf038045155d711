#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang in build-fuzz and runs each for
# FUZZ_SECONDS seconds (default 60) on a copy of its committed corpus, so that a CI run
# never changes the repository. Fails on any crash, sanitizer report, leak, timeout or
# out-of-memory, naming the input that caused it; prints libFuzzer's figures either way.
#
#   FUZZ_SECONDS=300 deploy/fuzz.sh          # a longer run
#   FUZZ_KEEP=dir deploy/fuzz.sh             # keep the grown corpora in dir (for -merge=1)
#   FUZZ_SEED=0 deploy/fuzz.sh               # a fresh random seed (CI uses 1, so that a red
#                                            # run replays the same inputs when rerun)
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keys on paths relative to the checkout, so a clone elsewhere (CI's) reuses objects.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
seconds=${FUZZ_SECONDS:-60}
build=${FUZZ_BUILD_DIR:-build-fuzz}
targets=(fuzz_case_parser fuzz_http_request)

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
# -O1 with line tables only, asserts on (as OSS-Fuzz builds): sanitizer reports name source
# lines, and the build takes about half the time of -O2 -g.
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIQSPH_FUZZ=ON \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
  "${launcher[@]}" >/dev/null
cmake --build "$build" --target "${targets[@]}" -j "$(nproc)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
for t in "${targets[@]}"; do
  cp -r "tests/fuzz/corpus/$t" "$work/$t"
  mkdir -p "$work/artifacts"
  dict=tests/fuzz/case.dict
  max_len=16384
  if [ "$t" = fuzz_http_request ]; then
    dict=tests/fuzz/http.dict
    max_len=32768  # room to reach the 16 KiB header limit
  fi
  echo "== $t: ${seconds} s on $(ls "$work/$t" | wc -l) corpus inputs"
  # One OpenMP thread: the start-up job of the HTTP target needs no more.
  rc=0
  OMP_NUM_THREADS=1 "$build/tests/fuzz/$t" "$work/$t" -dict="$dict" -max_len="$max_len" \
    -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$work/artifacts/$t-" >"$work/$t.log" 2>&1 || rc=$?
  # The last status line ("#N DONE cov: .. ft: .. corp: .. exec/s: ..") and the final stats.
  grep -E '^#[0-9]+' "$work/$t.log" | tail -n 1 || true
  grep -E '^stat::' "$work/$t.log" || true
  if [ "$rc" -ne 0 ] || ls "$work/artifacts/$t-"* >/dev/null 2>&1; then
    failed=1
    echo "!! $t failed (exit $rc); the end of its log:"
    tail -n 60 "$work/$t.log"
    for a in "$work/artifacts/$t-"*; do
      [ -e "$a" ] || continue
      echo "!! input $(basename "$a") (base64):"
      base64 -w 0 "$a" | head -c 20000 || true  # (head may cut base64 short: SIGPIPE)
      echo
    done
  fi
  if [ -n "${FUZZ_KEEP:-}" ]; then
    mkdir -p "$FUZZ_KEEP"
    rm -rf "${FUZZ_KEEP:?}/$t"
    cp -r "$work/$t" "$FUZZ_KEEP/$t"
    cp -r "$work/artifacts" "$FUZZ_KEEP/" 2>/dev/null || true
  fi
done
exit "$failed"
