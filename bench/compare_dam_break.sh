#!/bin/bash
# Interleaved before/after timing of bench_dualsphysics_dam_break (issue 15): this machine's
# speed drifts from hour to hour, so two builds are only compared in one sequence of runs,
# alternating old and new at each spacing and thread count.
#   bash bench/compare_dam_break.sh OLD_BENCH NEW_BENCH [dp list, default 0.005,0.001]
# OLD_BENCH and NEW_BENCH are bench_dualsphysics_dam_break binaries of the two builds (build
# the old one from a worktree of the old commit, with this benchmark's source copied in).
set -euo pipefail
old=$1 new=$2 spacings=${3:-0.005,0.001}
export OMP_WAIT_POLICY=passive
out=$(mktemp -d)
for dp in ${spacings//,/ }; do
  for threads in 1 2; do
    for which in old new; do
      bin=$old; [ "$which" = new ] && bin=$new
      echo "== $which dp=$dp threads=$threads"
      "$bin" --dp "$dp" --threads "$threads" --out "$out/$which" | sed -n '2,4p'
    done
  done
done
rm -rf "$out"
