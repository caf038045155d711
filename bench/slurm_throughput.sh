#!/bin/bash
# The Slurm executor's cost (issue 14 §3), on the local cluster of deploy/slurm-local.sh:
#   1. overhead per job: submit -> running -> result of a tiny case, executor = local against
#      executor = slurm, the median of N runs each (interleaved, local then slurm);
#   2. throughput: a 32-member study of short runs through Slurm with 1 node (all cores) and
#      with 2 nodes (half the cores each, two slurmd on this host under two NodeNames).
#   bash bench/slurm_throughput.sh [BUILD_DIR (build)] [N (5)]
# Needs root (the local cluster's daemons) and curl; prints a table to paste into RESULTS.md.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build} n=${2:-5}
liqsphd=$build/server/liqsphd
work=$(mktemp -d)
trap 'kill $(cat "$work"/*.pid 2>/dev/null) 2>/dev/null || true; bash deploy/slurm-local.sh stop; rm -rf "$work"' EXIT

start_daemon() {  # NAME FLAGS... -> port in $work/NAME.port
  local name=$1; shift
  rm -f "$work/$name.port"
  "$liqsphd" --port 0 --port-file "$work/$name.port" --data-dir "$work/$name" --progress-period 0.1 "$@" \
    2> "$work/$name.log" & echo $! > "$work/$name.pid"
  for _ in $(seq 1 100); do [ -s "$work/$name.port" ] && return; sleep 0.05; done
  echo "liqsphd $name did not start: $(cat "$work/$name.log")" >&2; exit 1
}
stop_daemon() { kill "$(cat "$work/$1.pid")"; wait "$(cat "$work/$1.pid")" 2>/dev/null || true; rm -f "$work/$1.pid"; }

python3 - "$work/tiny.json" "$work/study.json" <<'PY'
import json, sys
case = json.load(open("tests/server/data/tiny.json"))
case["numerics"]["end_time"] = 0.05
case["output"]["snapshot_times"] = [0.0, 0.05]
json.dump(case, open(sys.argv[1], "w"))
member = dict(case)
member["numerics"] = dict(case["numerics"], end_time=0.5)
member["output"] = dict(case["output"], snapshot_times=[0.0, 0.5])
ends = [round(0.5 + 0.001 * k, 4) for k in range(32)]  # 32 members, ~0.8 s of one core each
json.dump({"name": "slurm-throughput", "base": member,
           "axes": [{"name": "end", "pointer": "/numerics/end_time", "values": ends}]}, open(sys.argv[2], "w"))
PY

# submit -> running -> done of one job, seconds: "T_RUNNING T_DONE"
one_job() {
  python3 - "$1" "$work/tiny.json" <<'PY'
import json, sys, time, urllib.request
port, case = sys.argv[1], open(sys.argv[2], "rb").read()
url = f"http://127.0.0.1:{port}"
t0 = time.time()
req = urllib.request.Request(url + "/jobs", data=case, headers={"Content-Type": "application/json"})
job = json.load(urllib.request.urlopen(req))["jobID"]
t_run = None
while True:
    s = json.load(urllib.request.urlopen(f"{url}/jobs/{job}"))
    if t_run is None and s["status"] in ("running", "successful"):
        t_run = time.time() - t0
    if s["status"] in ("successful", "failed"):
        assert s["status"] == "successful", s
        print(f"{t_run:.3f} {time.time() - t0:.3f}")
        break
    time.sleep(0.02)
PY
}

median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

bash deploy/slurm-local.sh start --nodes 1 > /dev/null
eval "$(bash deploy/slurm-local.sh env)"
start_daemon local --cores 1 --threads-per-worker 1
start_daemon slurm --executor slurm --slurm-poll 0.2 --slurm-cpus-per-run 1
: > "$work/local.times"; : > "$work/slurm.times"
for _ in $(seq 1 "$n"); do
  one_job "$(cat "$work/local.port")" >> "$work/local.times"
  one_job "$(cat "$work/slurm.port")" >> "$work/slurm.times"
done
stop_daemon local; stop_daemon slurm
echo "| executor | submit -> running (median of $n) | submit -> result (median of $n) |"
echo "|---|---|---|"
for e in local slurm; do
  echo "| $e | $(cut -d' ' -f1 "$work/$e.times" | median) s | $(cut -d' ' -f2 "$work/$e.times" | median) s |"
done

study() {  # port -> wall seconds for the 32 members
  python3 - "$1" "$work/study.json" <<'PY'
import json, sys, time, urllib.request
port, body = sys.argv[1], open(sys.argv[2], "rb").read()
url = f"http://127.0.0.1:{port}"
t0 = time.time()
req = urllib.request.Request(url + "/studies", data=body, headers={"Content-Type": "application/json"})
members = [m["jobID"] for m in json.load(urllib.request.urlopen(req))["members"]]
left = set(members)
while left:
    for j in list(left):
        s = json.load(urllib.request.urlopen(f"{url}/jobs/{j}"))
        if s["status"] in ("successful", "failed"):
            assert s["status"] == "successful", s
            left.discard(j)
    time.sleep(0.1)
print(f"{time.time() - t0:.2f}")
PY
}
echo
echo "| executor | nodes x CPUs | 32 members, submit -> all done | members per minute |"
echo "|---|---|---|---|"
cores=$(env -u OMP_NUM_THREADS nproc)
rm -rf "$work/local"
start_daemon local --cores "$cores" --workers "$cores" --threads-per-worker 1
wall=$(study "$(cat "$work/local.port")")
stop_daemon local
echo "| local, $cores workers | 1 x $cores | $wall s | $(python3 -c "print(round(32 * 60 / $wall, 1))") |"
for nodes in 1 2; do
  bash deploy/slurm-local.sh start --nodes "$nodes" > /dev/null
  rm -rf "$work/slurm"
  start_daemon slurm --executor slurm --slurm-poll 0.2 --slurm-cpus-per-run 1
  wall=$(study "$(cat "$work/slurm.port")")
  stop_daemon slurm
  echo "| slurm | $nodes x $((cores / nodes)) | $wall s | $(python3 -c "print(round(32 * 60 / $wall, 1))") |"
done
